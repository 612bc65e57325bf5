#pragma once

#include <string>

namespace dealii
{
class ParameterHandler;
}

namespace sphfem
{
/// How one end of the bar is held during free vibration.
enum class EndCondition
{
  fixed,
  free
};

std::string to_string(EndCondition condition);

/// The 1D elastic bar every method discretises: length L, axial stiffness EA, linear density
/// rho_L, and the condition at each end.
struct Bar
{
  double length = 1.0;
  double axial_stiffness = 1.0;
  double linear_density = 1.0;
  EndCondition left = EndCondition::fixed;
  EndCondition right = EndCondition::fixed;

  /// c = sqrt(EA / rho_L).
  double wave_speed() const;

  /// A free-free bar has a rigid-body mode of zero frequency, which spectra skip.
  bool has_rigid_mode() const;

  /// omega_n / c of the n-th deformation mode, n = 1, 2, ... (formulas section 5):
  /// n pi / L for fixed-fixed and free-free, (2n - 1) pi / (2L) with one end free.
  double exact_wavenumber(unsigned int n) const;

  /// "fixed-fixed", "fixed-free", ...
  std::string end_conditions() const;

  static void declare_parameters(dealii::ParameterHandler& prm);
  static Bar from_parameters(dealii::ParameterHandler& prm);
};
} // namespace sphfem
