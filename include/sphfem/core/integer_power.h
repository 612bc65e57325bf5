#pragma once

#include <cmath>

namespace sphfem
{
/// x^n for a whole n: x^0 and x^1 exactly, without a call to std::pow; higher powers by
/// std::pow, whose result a product does not always reproduce in the last bit (x * x differs
/// from std::pow(x, 2) for about one x in a thousand).
inline double integer_power(const double x, const unsigned int n)
{
  return n == 0 ? 1.0 : n == 1 ? x : std::pow(x, n);
}
} // namespace sphfem
