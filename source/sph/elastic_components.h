#pragma once

// What the particle forms of elasticity share: which displacement components the faces hold, the
// signs their mirror ghosts carry, the folds of their operators, the stiffness as a matrix of
// strain components, and the rows shared among MPI ranks; not a public header.

#include <sphfem/core/boundary_condition.h>
#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/sparse_row_builder.h>
#include <sphfem/particles/mirror_particles.h>

#include <Eigen/Dense>

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <vector>

namespace sphfem::elastic
{
/// Operators on the extension by mirror ghosts folded onto the real particles, each with the
/// ghost signs of the field it acts on; a folded pattern depends on the columns alone, so it is
/// built once per pattern of the extension. The folds live as long as this.
template <int dim>
class SharedFolds
{
public:
  explicit SharedFolds(const MirrorExtension<dim>& extension)
    : extension(extension)
  {
  }

  const dealii::SparseMatrix<double>& fold(const dealii::SparseMatrix<double>& on_extended,
                                           const std::array<double, 2 * dim>& face_sign)
  {
    folded.push_back(std::make_unique<dealii::SparseMatrix<double>>());
    std::unique_ptr<dealii::SparsityPattern>& pattern =
        pattern_of[&on_extended.get_sparsity_pattern()];
    if (pattern)
      extension.fold_onto(on_extended, face_sign, *pattern, *folded.back());
    else
    {
      pattern = std::make_unique<dealii::SparsityPattern>();
      extension.fold(on_extended, face_sign, *pattern, *folded.back());
    }
    return *folded.back();
  }

private:
  const MirrorExtension<dim>& extension;
  std::map<const dealii::SparsityPattern*, std::unique_ptr<dealii::SparsityPattern>> pattern_of;
  /// After the patterns, so that the matrices go first.
  std::vector<std::unique_ptr<dealii::SparseMatrix<double>>> folded;
};

/// Whether a face with `condition`, face number `face`, holds displacement component c: a fixed
/// face every component, a roller the one normal to it.
inline bool
holds_component(const BoundaryCondition condition, const unsigned int face, const unsigned int c)
{
  return condition == BoundaryCondition::fixed ||
         (condition == BoundaryCondition::roller && face / 2 == c);
}

/// The signs of the ghosts of displacement component c across each face of a box: odd across
/// the faces that hold it, even across the others; free faces have no ghosts and periodic ones
/// images.
template <int dim>
std::array<double, 2 * dim> component_signs(const Domain<dim>& domain, const unsigned int c)
{
  std::array<double, 2 * dim> sign;
  sign.fill(1.0);
  if (domain.shape == Shape::box)
    for (unsigned int face = 0; face < 2 * dim; ++face)
      if (holds_component(domain.condition(face), face, c))
        sign[face] = -1.0;
  return sign;
}

/// The signs of the ghosts of the displacement gradient du_c/dx_l: those of u_c, times -1
/// across the faces normal to axis l.
template <int dim>
std::array<double, 2 * dim>
gradient_component_signs(const Domain<dim>& domain, const unsigned int c, const unsigned int l)
{
  std::array<double, 2 * dim> sign = component_signs(domain, c);
  sign[2 * l] *= -1.0;
  sign[2 * l + 1] *= -1.0;
  return sign;
}

/// Whether component c of a particle on the faces `faces` is held.
template <int dim>
bool is_held(const Domain<dim>& domain, const unsigned int faces, const unsigned int c)
{
  for (unsigned int face = 0; face < 2 * dim; ++face)
    if ((faces & (1u << face)) && holds_component(domain.condition(face), face, c))
      return true;
  return false;
}

/// C(a, j, c, l) / (rho c^2) as the matrix of the strain components (a, j) -> a dim + j.
template <int dim>
Eigen::MatrixXd stiffness_matrix(const Equation<dim>& equation)
{
  Eigen::MatrixXd C(dim * dim, dim * dim);
  for (unsigned int a = 0; a < dim; ++a)
    for (unsigned int j = 0; j < dim; ++j)
      for (unsigned int c = 0; c < dim; ++c)
        for (unsigned int l = 0; l < dim; ++l)
          C(a * dim + j, c * dim + l) = equation.stiffness_coefficient(a, j, c, l);
  return C;
}

/// What every elastic form does last: the strain rows, if given, with their points (every
/// particle's `positions`); the field output of the unknowns; under MPI, where every rank has
/// assembled the whole problem, the rows of the unknowns shared out in contiguous blocks for the
/// solvers (strain rows are refused there).
template <int dim>
void finish(DiscreteProblem<dim>& problem,
            std::optional<SparseRowBuilder>& strain_rows,
            const std::vector<dealii::Point<dim>>& positions,
            unsigned int n_boundary_parts);
} // namespace sphfem::elastic
