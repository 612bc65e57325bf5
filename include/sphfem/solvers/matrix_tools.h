#pragma once

#include <vector>

namespace dealii
{
template <typename number>
class SparseMatrix;
}

namespace sphfem
{
/// The matrix as a dense column-major array, the layout LAPACK takes.
std::vector<double> dense_column_major(const dealii::SparseMatrix<double>& matrix);

/// The largest row sum of |entries| (the infinity norm); 1 for an empty matrix, which stands
/// for the identity.
double infinity_norm(const dealii::SparseMatrix<double>& matrix);

/// The largest |i - j| of an entry: small for a bar's DoFs, numbered along it.
unsigned int bandwidth(const dealii::SparseMatrix<double>& matrix);

/// Whether every nonzero entry lies on the diagonal (a lumped mass).
bool is_diagonal(const dealii::SparseMatrix<double>& matrix);
} // namespace sphfem
