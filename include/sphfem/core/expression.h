#pragma once

#include <memory>
#include <string>

namespace dealii
{
template <int dim, typename Number>
class Function;
}

namespace sphfem
{
struct Bar;

/// `expression` as a function of x (deal.II's FunctionParser, muparser syntax) with the
/// constants pi, L, EA and rho of `bar`. Throws InputError naming `entry` if it does not parse
/// or is not finite at x = L/2.
std::unique_ptr<dealii::Function<1, double>>
parse_expression(const std::string& expression, const Bar& bar, const std::string& entry);

/// Throws InputError naming both entries unless `derivative` is the derivative of `f` (to a
/// fourth-order central difference, at eleven points of the bar).
void check_derivative(const dealii::Function<1, double>& f,
                      const dealii::Function<1, double>& derivative,
                      const Bar& bar,
                      const std::string& f_entry,
                      const std::string& derivative_entry);
} // namespace sphfem
