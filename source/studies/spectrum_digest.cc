#include <sphfem/studies/spectrum_digest.h>

#include <cmath>

namespace sphfem
{
double SpectrumDigest::fraction_within(const double tolerance) const
{
  unsigned int known = 0, within = 0;
  for (const SpectrumMode& mode : spectrum.modes)
    if (!std::isnan(mode.omega_ratio))
    {
      ++known;
      within += !mode.spurious && std::abs(mode.omega_ratio - 1.0) <= tolerance;
    }
  return known == 0 ? std::nan("") : double(within) / known;
}

unsigned int SpectrumDigest::first_mode_off(const double tolerance) const
{
  unsigned int first = 0;
  for (const SpectrumMode& mode : spectrum.modes)
    if (!mode.spurious && !std::isnan(mode.omega_ratio) &&
        std::abs(mode.omega_ratio - 1.0) > tolerance && (first == 0 || mode.n < first))
      first = mode.n;
  return first;
}

unsigned int SpectrumDigest::spurious() const
{
  unsigned int count = 0;
  for (const SpectrumMode& mode : spectrum.modes)
    count += mode.spurious;
  return count;
}
} // namespace sphfem
