#include <sphfem/core/bar.h>
#include <sphfem/studies/frequency_ratio_spectrum.h>

namespace sphfem
{
FrequencyRatioSpectrum
frequency_ratio_spectrum(const Bar& bar, const std::vector<std::complex<double>>& eigenvalues)
{
  FrequencyRatioSpectrum spectrum;
  std::size_t first = 0;
  if (bar.has_rigid_mode() && !eigenvalues.empty())
  {
    spectrum.has_rigid_mode = true;
    spectrum.rigid_mode_lambda = eigenvalues[0];
    first = 1;
  }
  for (std::size_t i = first; i < eigenvalues.size(); ++i)
  {
    const unsigned int n = i - first + 1;
    const std::complex<double> lambda = eigenvalues[i];
    spectrum.modes.push_back({n, lambda, std::sqrt(lambda).real() / bar.exact_wavenumber(n)});
  }
  return spectrum;
}
} // namespace sphfem
