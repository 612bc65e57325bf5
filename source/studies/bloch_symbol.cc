#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/domain.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/method.h>
#include <sphfem/studies/bloch_symbol.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <set>

namespace sphfem
{
namespace
{
/// The offset from `from` to `to` on the periodic unit box, each coordinate in [-1/2, 1/2).
template <int dim>
dealii::Tensor<1, dim> periodic_offset(const dealii::Point<dim>& from, const dealii::Point<dim>& to)
{
  dealii::Tensor<1, dim> r = to - from;
  for (unsigned int d = 0; d < dim; ++d)
    r[d] -= std::floor(r[d] + 0.5);
  return r;
}

/// The rows of the node at `point` (one per component), or an empty list if it has not every
/// component there.
template <int dim>
std::vector<unsigned int> node_rows(const DiscreteProblem<dim>& problem,
                                    const dealii::Point<dim>& point)
{
  std::vector<unsigned int> rows(dim, problem.size());
  for (unsigned int i = 0; i < problem.size(); ++i)
    if (problem.coordinates[i].distance(point) < 1e-12)
      rows[problem.component(i)] = i;
  if (std::count(rows.begin(), rows.end(), problem.size()) > 0)
    return {};
  return rows;
}

/// sum_j M(row_c, j) e^(i k . r_j) over the columns j of component d: the plane-wave matrix of
/// the rows of one node; the identity for an empty M. Also the largest |r_j|_inf it reached.
template <int dim>
Eigen::MatrixXcd plane_wave_matrix(const DiscreteProblem<dim>& problem,
                                   const dealii::SparseMatrix<double>& M,
                                   const std::vector<unsigned int>& rows,
                                   const dealii::Tensor<1, dim>& k,
                                   double& reach)
{
  if (M.empty())
    return Eigen::MatrixXcd::Identity(dim, dim);
  Eigen::MatrixXcd result = Eigen::MatrixXcd::Zero(dim, dim);
  for (unsigned int c = 0; c < dim; ++c)
    for (auto entry = M.begin(rows[c]); entry != M.end(rows[c]); ++entry)
    {
      const unsigned int j = entry->column();
      const dealii::Tensor<1, dim> r =
          periodic_offset(problem.coordinates[rows[c]], problem.coordinates[j]);
      for (unsigned int d = 0; d < dim; ++d)
        reach = std::max(reach, std::abs(r[d]));
      result(c, problem.component(j)) += entry->value() * std::exp(std::complex<double>(0, k * r));
    }
  return result;
}
} // namespace

template <int dim>
BlochSymbol<dim> elastic_bloch_symbol(const Method<dim>& method,
                                      const Domain<dim>& domain,
                                      const std::vector<dealii::Tensor<1, dim>>& k_dx)
{
  Domain<dim> box = domain;
  box.shape = Shape::box;
  box.edge_lengths.fill(1.0);
  box.conditions.assign(2 * dim, BoundaryCondition::periodic);
  method.check(box);

  // The method's own resolution, doubled until its rows' stencil fits well inside the box (a
  // stencil that reached half way round would alias with its images).
  for (unsigned int n = std::max(method.resolution(box), 8u);; n *= 2)
  {
    if (n > (dim == 2 ? 256u : 64u))
      throw InputError("its rows reach too far for a periodic box of " + std::to_string(n / 2) +
                       " spacings");
    const DiscreteProblem<dim> problem = method.eigenproblem(box, n);
    if (problem.distributed)
      throw InputError("the Bloch waves are taken from the whole matrices, on one MPI rank");
    std::set<double> distinct_x;
    for (const auto& point : problem.coordinates)
      distinct_x.insert(std::round(point[0] * 1e9) / 1e9);
    const double dx = 1.0 / distinct_x.size();

    // Two nodes near the middle: their plane-wave matrices must agree for the nodes to be all
    // alike.
    std::vector<std::vector<unsigned int>> nodes;
    dealii::Point<dim> middle;
    for (unsigned int d = 0; d < dim; ++d)
      middle[d] = 0.5;
    const auto nearest = [&](const dealii::Point<dim>& target) {
      unsigned int best = 0;
      for (unsigned int i = 1; i < problem.size(); ++i)
        if (problem.coordinates[i].distance(target) < problem.coordinates[best].distance(target))
          best = i;
      return problem.coordinates[best];
    };
    dealii::Point<dim> shifted = middle;
    shifted[0] += 0.37 / distinct_x.size() + 0.5 * dx;
    for (const dealii::Point<dim>& target : {middle, shifted})
    {
      nodes.push_back(node_rows(problem, nearest(target)));
      if (nodes.back().empty())
        throw InputError("a node near the middle of the periodic box does not carry every "
                         "component");
    }

    double reach = 0.0;
    const auto matrices = [&](const std::vector<unsigned int>& rows,
                              const dealii::Tensor<1, dim>& k) {
      return std::make_pair(plane_wave_matrix(problem, problem.A, rows, k, reach),
                            plane_wave_matrix(problem, problem.B, rows, k, reach));
    };
    dealii::Tensor<1, dim> probe;
    for (unsigned int d = 0; d < dim; ++d)
      probe[d] = (0.7 + 0.3 * d) / dx;
    const auto first = matrices(nodes[0], probe), second = matrices(nodes[1], probe);
    if (reach > 0.5 - 2.0 * dx)
      continue;
    const double scale = first.first.norm() + second.first.norm();
    if ((first.first - second.first).norm() > 1e-9 * scale ||
        (first.second - second.second).norm() > 1e-9 * (first.second.norm() + 1.0))
      throw InputError("its nodes are not all alike (FE_Q(p) with p > 1 has vertex, edge and "
                       "interior nodes): its Bloch waves have optical branches, not drawn here");

    BlochSymbol<dim> symbol;
    symbol.spacing = dx;
    for (const auto& wave : k_dx)
    {
      const dealii::Tensor<1, dim> k = wave / dx;
      const auto [A, B] = matrices(nodes[0], k);
      const Eigen::ComplexEigenSolver<Eigen::MatrixXcd> solver(B.inverse() * A);
      // P: the eigenvector most nearly along k.
      const Eigen::VectorXcd direction = [&] {
        Eigen::VectorXcd unit(dim);
        for (unsigned int d = 0; d < dim; ++d)
          unit[d] = wave[d] / wave.norm();
        return unit;
      }();
      std::vector<double> alignment(dim);
      for (unsigned int b = 0; b < dim; ++b)
        alignment[b] = std::abs(direction.dot(solver.eigenvectors().col(b))) /
                       solver.eigenvectors().col(b).norm();
      const unsigned int p_branch =
          std::max_element(alignment.begin(), alignment.end()) - alignment.begin();
      std::vector<BlochBranch> branches{{"P", solver.eigenvalues()[p_branch]}};
      for (unsigned int b = 0; b < dim; ++b)
        if (b != p_branch)
          branches.push_back({"S", solver.eigenvalues()[b]});
      std::sort(branches.begin() + 1, branches.end(),
                [](const auto& a, const auto& b) { return a.lambda.real() < b.lambda.real(); });
      symbol.branches.push_back(branches);
    }
    return symbol;
  }
}

template BlochSymbol<1>
elastic_bloch_symbol(const Method<1>&, const Domain<1>&, const std::vector<dealii::Tensor<1, 1>>&);
template BlochSymbol<2>
elastic_bloch_symbol(const Method<2>&, const Domain<2>&, const std::vector<dealii::Tensor<1, 2>>&);
template BlochSymbol<3>
elastic_bloch_symbol(const Method<3>&, const Domain<3>&, const std::vector<dealii::Tensor<1, 3>>&);
} // namespace sphfem
