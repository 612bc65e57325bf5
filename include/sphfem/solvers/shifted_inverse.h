#pragma once

#include <memory>
#include <string>

namespace dealii
{
template <typename number>
class Vector;
} // namespace dealii

namespace sphfem
{
struct MatrixPair;

/// (A - shift B)^-1 of a pair whose matrices are whole on this process, factorised once: by
/// CHOLMOD's supernodal Cholesky when the pair is symmetric, the shift not positive (then
/// A - shift B is positive definite for the positive semi-definite A of every method here)
/// and the matrix not banded (a 2D or 3D mesh's: with a nested-dissection ordering Cholesky is
/// several times faster and smaller than an LU there, ten times in 3D), by UMFPACK's LU
/// otherwise (a bar's banded matrix, a non-symmetric operator, a shift inside the spectrum) or
/// when Cholesky finds the matrix not positive definite after all; a matrix that is not banded
/// is ordered by METIS and solved without iterative refinement.
class ShiftedInverse
{
public:
  ShiftedInverse(const MatrixPair& problem, double shift);
  ~ShiftedInverse();

  void vmult(dealii::Vector<double>& dst, const dealii::Vector<double>& src) const;

  /// "CHOLMOD" or "UMFPACK".
  std::string factorisation() const;

  /// Whether a solve with the factors, level-2 BLAS on their supernodes, is to run on one BLAS
  /// thread: a second thread only spins between the calls on narrow supernodes (a 2D mesh's)
  /// or small factors, and shortens the solve by 7 to 18% on wide ones (3D FE_Q(2), the nested
  /// elastic forms, whose rows reach two supports). True unless CHOLMOD's factor holds at least
  /// `wide_factor_entries_per_column` entries a column on average and `large_factor_entries`
  /// in all.
  bool solves_on_one_blas_thread() const;

  static constexpr double wide_factor_entries_per_column = 256;
  static constexpr double large_factor_entries = 4e6;

private:
  struct Implementation;
  std::unique_ptr<Implementation> implementation;
};
} // namespace sphfem
