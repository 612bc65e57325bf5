#pragma once

// The zeros of a characteristic function found by scanning for sign changes; not a public
// header.

#include <boost/math/tools/toms748_solve.hpp>

#include <cstdint>
#include <vector>

namespace sphfem
{
/// The zero of f in [a, b], where f(a) and f(b) have opposite signs, to full double precision
/// (Alefeld, Potra and Shi's TOMS 748 algorithm, from Boost.Math).
template <typename Function>
double bracketed_zero(const Function& f, double a, double b, double f_a, double f_b)
{
  std::uintmax_t iterations = 200;
  const auto bracket = boost::math::tools::toms748_solve(
      f, a, b, f_a, f_b, boost::math::tools::eps_tolerance<double>(), iterations);
  return 0.5 * (bracket.first + bracket.second);
}

/// The zeros of one function found so far, in increasing order, and how far it has been
/// scanned: a zero is certain to be found when no two zeros lie within one step.
struct ScannedZeros
{
  ScannedZeros(const double start, const double value_at_start)
    : scanned_to(start)
    , value_there(value_at_start)
  {
  }

  template <typename Function>
  void scan(const Function& f, const double bound, const double step)
  {
    while (scanned_to < bound)
    {
      const double a = scanned_to, b = a + step;
      const double f_a = value_there, f_b = f(b);
      if (f_b == 0.0)
      {
        zeros.push_back(b);
        // The sign just after the zero; the next zero is more than a step away.
        value_there = -f_a;
      }
      else
      {
        if ((f_a < 0.0) != (f_b < 0.0))
          zeros.push_back(bracketed_zero(f, a, b, f_a, f_b));
        value_there = f_b;
      }
      scanned_to = b;
    }
  }

  std::vector<double> zeros;
  double scanned_to;
  double value_there;
};
} // namespace sphfem
