#include <sphfem/core/sort_indices.h>
#include <sphfem/particles/neighbour_list.h>
#include <sphfem/particles/particle_set.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

namespace sphfem
{
namespace
{
/// Volumes from the midpoints between neighbours (a half cell at each end).
std::vector<double> midpoint_volumes(const std::vector<dealii::Point<1>>& x)
{
  std::vector<double> volume(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    const double left = i == 0 ? x[0][0] : 0.5 * (x[i - 1][0] + x[i][0]);
    const double right = i + 1 == x.size() ? x.back()[0] : 0.5 * (x[i][0] + x[i + 1][0]);
    volume[i] = right - left;
  }
  return volume;
}

/// The two end faces of a bar of n particles.
std::vector<unsigned int> end_faces(const unsigned int n)
{
  std::vector<unsigned int> faces(n, 0);
  faces.front() = 1u << 0;
  faces.back() = 1u << 1;
  return faces;
}
} // namespace

template <int dim>
dealii::Tensor<1, dim> ParticleSet<dim>::outward_normal(const unsigned int i) const
{
  if (!normals.empty())
    return normals[i];
  dealii::Tensor<1, dim> normal;
  for (unsigned int face = 0; face < 2 * dim; ++face)
    if (faces[i] & (1u << face))
      normal[face / 2] += face % 2 == 0 ? -1.0 : 1.0;
  const double norm = normal.norm();
  return norm > 0.0 ? normal / norm : normal;
}

template <int dim>
double ParticleSet<dim>::local_spacing(const unsigned int i) const
{
  if constexpr (dim == 1)
  {
    if (i == 0)
      return position[1][0] - position[0][0];
    if (i + 1 == size())
      return position[i][0] - position[i - 1][0];
    return 0.5 * (position[i + 1][0] - position[i - 1][0]);
  }
  (void)i;
  return *std::max_element(spacing.begin(), spacing.end());
}

template <int dim>
std::array<unsigned int, dim>
ParticleSet<dim>::lattice_counts(const std::array<double, dim>& edge_lengths, const unsigned int n)
{
  std::array<unsigned int, dim> count;
  for (unsigned int k = 0; k < dim; ++k)
    count[k] =
        k == 0 ? n : std::max(2l, std::lround((n - 1) * edge_lengths[k] / edge_lengths[0]) + 1);
  return count;
}

template <int dim>
ParticleSet<dim> ParticleSet<dim>::lattice(const std::array<double, dim>& edge_lengths,
                                           const unsigned int n,
                                           const bool half_boundary_volumes)
{
  AssertThrow(n >= 2, dealii::ExcMessage("a particle set needs at least two particles"));
  const std::array<unsigned int, dim> count = lattice_counts(edge_lengths, n);
  ParticleSet particles;
  double cell_volume = 1.0;
  unsigned int total = 1;
  for (unsigned int k = 0; k < dim; ++k)
  {
    particles.spacing[k] = edge_lengths[k] / (count[k] - 1);
    cell_volume *= particles.spacing[k];
    total *= count[k];
  }
  for (unsigned int index = 0; index < total; ++index)
  {
    dealii::Point<dim> x;
    unsigned int faces = 0, rest = index;
    double volume = cell_volume;
    for (unsigned int k = 0; k < dim; ++k)
    {
      const unsigned int i = rest % count[k];
      rest /= count[k];
      // The last particle sits on the face exactly.
      x[k] = i + 1 == count[k] ? edge_lengths[k] : i * particles.spacing[k];
      if (i == 0 || i + 1 == count[k])
      {
        faces |= 1u << (2 * k + (i == 0 ? 0 : 1));
        if (half_boundary_volumes)
          volume *= 0.5;
      }
    }
    particles.position.push_back(x);
    particles.volume.push_back(volume);
    particles.faces.push_back(faces);
  }
  return particles;
}

template <int dim>
ParticleSet<dim> ParticleSet<dim>::perturbed(const std::array<double, dim>& edge_lengths,
                                             const unsigned int n,
                                             const double fraction,
                                             const unsigned int seed)
{
  ParticleSet particles = lattice(edge_lengths, n, false);
  particles.perturb_interior(fraction, seed);
  if constexpr (dim == 1)
    particles.volume = midpoint_volumes(particles.position);
  return particles;
}

template <int dim>
void ParticleSet<dim>::perturb_interior(const double fraction, const unsigned int seed)
{
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> shift(-fraction, fraction);
  for (unsigned int i = 0; i < size(); ++i)
    if (!on_boundary(i))
      for (unsigned int k = 0; k < dim; ++k)
        position[i][k] += shift(generator) * spacing[k];
}

template <int dim>
void ParticleSet<dim>::make_periodic(const std::array<bool, dim>& periodic,
                                     const bool half_boundary_volumes)
{
  unsigned int upper = 0, both = 0;
  for (unsigned int k = 0; k < dim; ++k)
    if (periodic[k])
    {
      upper |= 1u << (2 * k + 1);
      both |= 3u << (2 * k);
    }
  if (upper == 0)
    return;
  std::vector<unsigned int> kept;
  for (unsigned int i = 0; i < size(); ++i)
    if ((faces[i] & upper) == 0)
      kept.push_back(i);
  *this = subset(kept);
  for (unsigned int i = 0; i < size(); ++i)
  {
    if (half_boundary_volumes)
      for (unsigned int k = 0; k < dim; ++k)
        if (periodic[k] && (faces[i] & (1u << (2 * k))))
          volume[i] *= 2.0;
    faces[i] &= ~both;
  }
}

template <int dim>
ParticleSet<dim> ParticleSet<dim>::subset(const std::vector<unsigned int>& indices) const
{
  ParticleSet part;
  part.spacing = spacing;
  for (const unsigned int i : indices)
  {
    part.position.push_back(position[i]);
    part.volume.push_back(volume[i]);
    if (!smoothing_length.empty())
      part.smoothing_length.push_back(smoothing_length[i]);
    part.faces.push_back(faces[i]);
    if (!normals.empty())
      part.normals.push_back(normals[i]);
    if (!ghost.empty())
      part.ghost.push_back(ghost[i]);
  }
  return part;
}

template <int dim>
void ParticleSet<dim>::set_smoothing_lengths(const double ratio)
{
  smoothing_length.resize(size());
  for (unsigned int i = 0; i < size(); ++i)
    smoothing_length[i] = ratio * local_spacing(i);
}

namespace bar_particles
{
ParticleSet<1> uniform(const unsigned int n, const double length, const bool half_end_volumes)
{
  return ParticleSet<1>::lattice({{length}}, n, half_end_volumes);
}

ParticleSet<1>
perturbed(const unsigned int n, const double length, const double fraction, const unsigned int seed)
{
  return ParticleSet<1>::perturbed({{length}}, n, fraction, seed);
}

ParticleSet<1> graded(const unsigned int n, const double length, const double last_over_first)
{
  AssertThrow(n >= 2, dealii::ExcMessage("a particle set needs at least two particles"));
  ParticleSet<1> particles;
  // Spacings dx_0 ratio^k, k = 0 .. n-2, adding up to the length; the ratio is such that the
  // last spacing is last_over_first times the first, whatever n, so that refining keeps the
  // shape of the distribution.
  const double ratio = n > 2 ? std::pow(last_over_first, 1.0 / (n - 2)) : 1.0;
  double total = 0.0;
  for (unsigned int k = 0; k + 1 < n; ++k)
    total += std::pow(ratio, k);
  double x = 0.0;
  particles.position.emplace_back(0.0);
  for (unsigned int k = 0; k + 1 < n; ++k)
  {
    x += length * std::pow(ratio, k) / total;
    particles.position.emplace_back(x);
  }
  particles.position.back()[0] = length;
  particles.volume = midpoint_volumes(particles.position);
  particles.faces = end_faces(n);
  particles.spacing = {{length / (n - 1)}};
  return particles;
}
} // namespace bar_particles

template <int dim>
NeighbourList<dim>::NeighbourList(const ParticleSet<dim>& particles, const double support_factor)
{
  const unsigned int n = particles.size();
  start.reserve(n + 1);
  start.push_back(0);
  if constexpr (dim == 1)
  {
    // In the order of x (the bar's sets are sorted already; ghosts are appended at the end).
    std::vector<unsigned int> order(n);
    for (unsigned int i = 0; i < n; ++i)
      order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](const unsigned int a, const unsigned int b) {
      return particles.position[a][0] < particles.position[b][0];
    });
    std::vector<double> x(n);
    for (unsigned int k = 0; k < n; ++k)
      x[k] = particles.position[order[k]][0];
    for (unsigned int i = 0; i < n; ++i)
    {
      const double xi = particles.position[i][0];
      const double radius = support_factor * particles.smoothing_length[i];
      const auto first = std::upper_bound(x.begin(), x.end(), xi - radius);
      const auto last = std::lower_bound(x.begin(), x.end(), xi + radius);
      neighbours.push_back(i);
      for (auto j = first; j != last; ++j)
        if (order[j - x.begin()] != i)
          neighbours.push_back(order[j - x.begin()]);
      start.push_back(neighbours.size());
    }
    return;
  }

  // Cells half as wide as the largest support: every neighbour of a particle is at most two
  // cells away along each axis. Narrower cells than the support cut the particles whose distance
  // is computed to about (5 / 6)^d of those of 3^d cells as wide as it.
  constexpr int reach = 2;
  double width = 0.0;
  dealii::Point<dim> lower = particles.position[0], upper = particles.position[0];
  for (unsigned int i = 0; i < n; ++i)
  {
    width = std::max(width, support_factor * particles.smoothing_length[i]);
    for (unsigned int k = 0; k < dim; ++k)
    {
      lower[k] = std::min(lower[k], particles.position[i][k]);
      upper[k] = std::max(upper[k], particles.position[i][k]);
    }
  }
  // A little wider than support / reach, so that the rounding of a cell index never puts two
  // particles nearer than the support more than `reach` cells apart (it did, for a neighbour at
  // the support's distance on a lattice that begins off the origin).
  width *= (1.0 + 1e-9) / reach;
  std::array<int, dim> cells;
  for (unsigned int k = 0; k < dim; ++k)
    cells[k] = std::max(1, static_cast<int>((upper[k] - lower[k]) / width) + 1);
  const auto cell_of = [&](const dealii::Point<dim>& x) {
    std::array<int, dim> c;
    for (unsigned int k = 0; k < dim; ++k)
      c[k] = std::min(cells[k] - 1, static_cast<int>((x[k] - lower[k]) / width));
    return c;
  };
  const auto flat = [&](const std::array<int, dim>& c) {
    int index = 0;
    for (int k = dim - 1; k >= 0; --k)
      index = index * cells[k] + c[k];
    return index;
  };
  int n_cells = 1;
  for (unsigned int k = 0; k < dim; ++k)
    n_cells *= cells[k];
  // The particles sorted by cell (a counting sort, increasing index within a cell), with their
  // positions beside them: the cells of one row along x are then one contiguous range.
  std::vector<unsigned int> cell_start(n_cells + 1, 0), home_cell(n);
  for (unsigned int i = 0; i < n; ++i)
  {
    home_cell[i] = flat(cell_of(particles.position[i]));
    ++cell_start[home_cell[i] + 1];
  }
  for (int c = 0; c < n_cells; ++c)
    cell_start[c + 1] += cell_start[c];
  std::vector<unsigned int> member(n);
  std::vector<dealii::Point<dim>> member_position(n);
  {
    std::vector<unsigned int> next(cell_start.begin(), cell_start.end() - 1);
    for (unsigned int i = 0; i < n; ++i)
    {
      const unsigned int slot = next[home_cell[i]]++;
      member[slot] = i;
      member_position[slot] = particles.position[i];
    }
  }

  // The rows of cells around a cell: (2 reach + 1)^(d - 1) offsets across x, each a run of up
  // to 2 reach + 1 cells along x.
  constexpr int span = 2 * reach + 1;
  int n_rows = 1;
  for (unsigned int k = 1; k < dim; ++k)
    n_rows *= span;
  neighbours.reserve(std::size_t(n) * 8);
  std::vector<std::uint64_t> marks;
  for (unsigned int i = 0; i < n; ++i)
  {
    const double radius = support_factor * particles.smoothing_length[i];
    const dealii::Point<dim>& x = particles.position[i];
    const std::array<int, dim> home = cell_of(x);
    neighbours.push_back(i);
    const std::size_t first_other = neighbours.size();
    for (int row = 0; row < n_rows; ++row)
    {
      std::array<int, dim> low = home, high = home;
      bool inside = true;
      for (int k = 1, rest = row; k < dim; ++k, rest /= span)
      {
        low[k] = high[k] = home[k] + rest % span - reach;
        inside = inside && low[k] >= 0 && low[k] < cells[k];
      }
      if (!inside)
        continue;
      low[0] = std::max(0, home[0] - reach);
      high[0] = std::min(cells[0] - 1, home[0] + reach);
      const unsigned int last = cell_start[flat(high) + 1];
      for (unsigned int slot = cell_start[flat(low)]; slot < last; ++slot)
        if (member[slot] != i && x.distance(member_position[slot]) < radius)
          neighbours.push_back(member[slot]);
    }
    sort_distinct_indices(neighbours.data() + first_other, neighbours.data() + neighbours.size(),
                          marks);
    start.push_back(neighbours.size());
  }
}

template struct ParticleSet<1>;
template struct ParticleSet<2>;
template struct ParticleSet<3>;
template class NeighbourList<1>;
template class NeighbourList<2>;
template class NeighbourList<3>;
} // namespace sphfem
