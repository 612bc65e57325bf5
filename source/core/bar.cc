#include <sphfem/core/bar.h>
#include <sphfem/core/parameter_declaration.h>

#include <deal.II/base/numbers.h>
#include <deal.II/base/parameter_handler.h>

#include <cmath>

namespace sphfem
{
std::string to_string(const EndCondition condition)
{
  return condition == EndCondition::fixed ? "fixed" : "free";
}

double Bar::wave_speed() const
{
  return std::sqrt(axial_stiffness / linear_density);
}

bool Bar::has_rigid_mode() const
{
  return left == EndCondition::free && right == EndCondition::free;
}

double Bar::exact_wavenumber(const unsigned int n) const
{
  const double pi = dealii::numbers::PI;
  if (left == right)
    return n * pi / length;
  return (2.0 * n - 1.0) * pi / (2.0 * length);
}

std::string Bar::end_conditions() const
{
  return to_string(left) + "-" + to_string(right);
}

void Bar::declare_parameters(dealii::ParameterHandler& prm)
{
  prm.enter_subsection("Bar");
  declare_entry(prm, "Length", "1", PositiveDouble(), "Length L of the bar; it occupies [0, L].");
  declare_entry(prm, "Axial stiffness", "1", PositiveDouble(),
                "Axial stiffness EA (Young's modulus times cross-section area).");
  declare_entry(prm, "Linear density", "1", PositiveDouble(),
                "Mass per unit length rho_L; the wave speed is c = sqrt(EA / rho_L).");
  const char* end_documentation =
      "Condition at this end during free vibration: fixed (u = 0, the unknown is eliminated) "
      "or free (zero end force). A free-free bar has a rigid-body mode, which spectra report "
      "and skip.";
  declare_entry(prm, "Left end", "fixed", dealii::Patterns::Selection("fixed|free"),
                end_documentation);
  declare_entry(prm, "Right end", "fixed", dealii::Patterns::Selection("fixed|free"),
                end_documentation);
  prm.leave_subsection();
}

Bar Bar::from_parameters(dealii::ParameterHandler& prm)
{
  const auto end_condition = [&](const char* entry) {
    return prm.get(entry) == "fixed" ? EndCondition::fixed : EndCondition::free;
  };
  Bar bar;
  prm.enter_subsection("Bar");
  bar.length = prm.get_double("Length");
  bar.axial_stiffness = prm.get_double("Axial stiffness");
  bar.linear_density = prm.get_double("Linear density");
  bar.left = end_condition("Left end");
  bar.right = end_condition("Right end");
  prm.leave_subsection();
  return bar;
}
} // namespace sphfem
