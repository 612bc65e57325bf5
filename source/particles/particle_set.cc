#include <sphfem/particles/particle_set.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace sphfem
{
namespace
{
/// Volumes from the midpoints between neighbours (a half cell at each end).
std::vector<double> midpoint_volumes(const std::vector<double>& x)
{
  std::vector<double> volume(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    const double left = i == 0 ? x[0] : 0.5 * (x[i - 1] + x[i]);
    const double right = i + 1 == x.size() ? x.back() : 0.5 * (x[i] + x[i + 1]);
    volume[i] = right - left;
  }
  return volume;
}
} // namespace

double ParticleSet::local_spacing(const unsigned int i) const
{
  if (i == 0)
    return position[1] - position[0];
  if (i + 1 == size())
    return position[i] - position[i - 1];
  return 0.5 * (position[i + 1] - position[i - 1]);
}

ParticleSet
ParticleSet::uniform(const unsigned int n, const double length, const bool half_end_volumes)
{
  AssertThrow(n >= 2, dealii::ExcMessage("a particle set needs at least two particles"));
  ParticleSet particles;
  const double dx = length / (n - 1);
  for (unsigned int j = 0; j < n; ++j)
    particles.position.push_back(j * dx);
  particles.position.back() = length;
  particles.volume.assign(n, dx);
  if (half_end_volumes)
    particles.volume.front() = particles.volume.back() = 0.5 * dx;
  return particles;
}

ParticleSet ParticleSet::perturbed(const unsigned int n,
                                   const double length,
                                   const double fraction,
                                   const unsigned int seed)
{
  ParticleSet particles = uniform(n, length, false);
  const double dx = length / (n - 1);
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> shift(-fraction, fraction);
  for (unsigned int j = 1; j + 1 < n; ++j)
    particles.position[j] += shift(generator) * dx;
  particles.volume = midpoint_volumes(particles.position);
  return particles;
}

ParticleSet
ParticleSet::graded(const unsigned int n, const double length, const double last_over_first)
{
  AssertThrow(n >= 2, dealii::ExcMessage("a particle set needs at least two particles"));
  ParticleSet particles;
  // Spacings dx_0 ratio^k, k = 0 .. n-2, adding up to the length; the ratio is such that the
  // last spacing is last_over_first times the first, whatever n, so that refining keeps the
  // shape of the distribution.
  const double ratio = n > 2 ? std::pow(last_over_first, 1.0 / (n - 2)) : 1.0;
  double total = 0.0;
  for (unsigned int k = 0; k + 1 < n; ++k)
    total += std::pow(ratio, k);
  double x = 0.0;
  particles.position.push_back(0.0);
  for (unsigned int k = 0; k + 1 < n; ++k)
  {
    x += length * std::pow(ratio, k) / total;
    particles.position.push_back(x);
  }
  particles.position.back() = length;
  particles.volume = midpoint_volumes(particles.position);
  return particles;
}

void ParticleSet::set_smoothing_lengths(const double ratio)
{
  smoothing_length.resize(size());
  for (unsigned int i = 0; i < size(); ++i)
    smoothing_length[i] = ratio * local_spacing(i);
}

NeighbourList::NeighbourList(const ParticleSet& particles, const double support_factor)
  : neighbours(particles.size())
{
  const auto& x = particles.position;
  for (unsigned int i = 0; i < particles.size(); ++i)
  {
    const double radius = support_factor * particles.smoothing_length[i];
    const auto first = std::upper_bound(x.begin(), x.end(), x[i] - radius);
    const auto last = std::lower_bound(x.begin(), x.end(), x[i] + radius);
    neighbours[i].push_back(i);
    for (auto j = first; j != last; ++j)
      if (static_cast<unsigned int>(j - x.begin()) != i)
        neighbours[i].push_back(j - x.begin());
  }
}
} // namespace sphfem
