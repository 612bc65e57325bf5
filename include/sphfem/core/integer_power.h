#pragma once

namespace sphfem
{
/// x^n for a whole n by repeated multiplication: exact for n = 0 and 1, and for higher n the
/// n - 1 products, within (n - 1) / 2 ulp; std::pow costs 20 to 40 times as much, and the
/// particle operators take several such powers per neighbour.
inline double integer_power(const double x, const unsigned int n)
{
  double result = n == 0 ? 1.0 : x;
  for (unsigned int k = 1; k < n; ++k)
    result *= x;
  return result;
}
} // namespace sphfem
