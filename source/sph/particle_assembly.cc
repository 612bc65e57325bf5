#include <sphfem/core/distributed_matrix_pair.h>
#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/method.h>
#include <sphfem/core/parallel.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/selection_table.h>
#include <sphfem/core/sparse_row_builder.h>
#include <sphfem/kernels/kernel.h>
#include <sphfem/output/point_cloud_output.h>
#include <sphfem/particles/clipped_lattice.h>
#include <sphfem/particles/mesh_node_particles.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/solvers/distributed_matrix.h>
#include <sphfem/sph/particle_method.h>

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numeric>
#include <optional>
#include <sstream>

#include "mirror_signs.h"

namespace sphfem
{
template <int dim>
typename ParticleMethod<dim>::OwnedRows
ParticleMethod<dim>::owned_rows(const ParticleSet<dim>& particles,
                                const Domain<dim>& domain,
                                const std::array<double, 2 * dim>& face_sign,
                                const ParticlePartition<dim>& partition,
                                const std::vector<GhostOffset>& ghost_offsets) const
{
  // The Laplacian and the x-derivative of each offset's ghost values, at the first n particles
  // of the assembly.
  const auto of_offsets = [&](const Assembled& assembly, const unsigned int n, OwnedRows& rows) {
    for (const GhostOffset& ghost_offset : ghost_offsets)
    {
      dealii::Vector<double> laplacian(n), x_derivative(n);
      if (assembly.extension)
      {
        const dealii::Vector<double> offsets = assembly.extension->ghost_offsets(ghost_offset);
        dealii::Vector<double> product(offsets.size());
        assembly.on_extension.laplacian.vmult(product, offsets);
        for (unsigned int i = 0; i < n; ++i)
          laplacian[i] = product[i];
        assembly.on_extension.gradient[0].vmult(product, offsets);
        for (unsigned int i = 0; i < n; ++i)
          x_derivative[i] = product[i];
      }
      rows.laplacian_of_offsets.push_back(std::move(laplacian));
      rows.x_derivative_of_offsets.push_back(std::move(x_derivative));
    }
  };
  OwnedRows rows;
  if (partition.is_whole())
  {
    Assembled assembly = assembled(particles, domain, face_sign);
    of_offsets(assembly, particles.size(), rows);
    rows.operators = std::move(assembly.operators);
    return rows;
  }

  // Every rank fails together, with the message of the whole set. A rank may own nothing.
  const ParticleSet<dim> local = partition.local_particles(particles);
  std::optional<Assembled> assembly;
  bool failed = false;
  if (!partition.owned.empty())
    try
    {
      assembly.emplace(assembled(local, domain, face_sign));
    }
    catch (const std::exception&)
    {
      failed = true;
    }
  if (partition.spans_ranks)
    failed = dealii::Utilities::MPI::max(failed ? 1u : 0u, MPI_COMM_WORLD) > 0;
  if (failed)
  {
    assembled(particles, domain, face_sign);
    AssertThrow(false, dealii::ExcMessage("the assembly failed on a rank's particles and not "
                                          "on the whole set"));
  }

  // The owned rows, renumbered to the whole set.
  const unsigned int n = particles.size();
  const std::vector<unsigned int> whole_index = partition.local();
  const auto renumbered = [&](const dealii::SparseMatrix<double>& on_local,
                              dealii::SparsityPattern& pattern,
                              dealii::SparseMatrix<double>& whole) {
    SparseRowBuilder builder(n, n);
    for (unsigned int l = 0; l < local.size(); ++l)
      if (!local.is_ghost(l))
      {
        builder.reserve(whole_index[l], on_local.get_row_length(l));
        for (auto entry = on_local.begin(l); entry != on_local.end(l); ++entry)
          builder.add(whole_index[l], whole_index[entry->column()], entry->value());
      }
    builder.build(pattern, whole);
  };
  if (!assembly)
    assembly.emplace();
  for (unsigned int k = 0; k <= dim; ++k)
    rows.operators.patterns.push_back(std::make_shared<dealii::SparsityPattern>());
  for (unsigned int k = 0; k < dim; ++k)
    renumbered(assembly->operators.gradient[k], *rows.operators.patterns[k],
               rows.operators.gradient[k]);
  renumbered(assembly->operators.laplacian, *rows.operators.patterns[dim],
             rows.operators.laplacian);
  OwnedRows local_rows;
  of_offsets(*assembly, local.size(), local_rows);
  const auto to_whole = [&](const std::vector<dealii::Vector<double>>& on_local,
                            std::vector<dealii::Vector<double>>& whole) {
    for (const auto& values : on_local)
    {
      whole.emplace_back(n);
      for (unsigned int l = 0; l < local.size(); ++l)
        if (!local.is_ghost(l))
          whole.back()[whole_index[l]] = values[l];
    }
  };
  to_whole(local_rows.laplacian_of_offsets, rows.laplacian_of_offsets);
  to_whole(local_rows.x_derivative_of_offsets, rows.x_derivative_of_offsets);
  return rows;
}

template <int dim>
typename ParticleMethod<dim>::Assembled
ParticleMethod<dim>::assembled(const ParticleSet<dim>& particles,
                               const Domain<dim>& domain,
                               const std::array<double, 2 * dim>& face_sign,
                               const bool gradient_only,
                               const bool fold_onto_particles) const
{
  const auto kernel = create_kernel(settings.kernel, dim);
  const auto assemble_on = [&](const ParticleSet<dim>& set) {
    return gradient_only ? assemble_gradient(set, *kernel) : assemble(set, *kernel);
  };
  const auto build = [&](const ParticleSet<dim>& set) {
    Assembled result;
    const std::array<bool, dim> periodic = mirror::periodic_axes(domain);
    const unsigned int mirrored = settings.boundary_treatment == BoundaryTreatment::mirror
                                      ? mirror::mirrored_faces(domain)
                                      : 0u;
    if (mirrored == 0 && std::none_of(periodic.begin(), periodic.end(), [](bool p) { return p; }))
    {
      result.operators = assemble_on(set);
      return result;
    }
    const double largest_h =
        *std::max_element(set.smoothing_length.begin(), set.smoothing_length.end());
    const double layer = mirror::ghost_layer(kernel->support_factor(), largest_h);
    result.extension = std::make_unique<MirrorExtension<dim>>(set, domain.edge_lengths, face_sign,
                                                              layer, periodic, mirrored);
    result.on_extension = assemble_on(result.extension->particles());
    if (!fold_onto_particles)
      return result;
    for (unsigned int k = 0; k <= dim; ++k)
      result.operators.patterns.push_back(std::make_shared<dealii::SparsityPattern>());
    for (unsigned int k = 0; k < dim; ++k)
      result.extension->fold(result.on_extension.gradient[k], *result.operators.patterns[k],
                             result.operators.gradient[k]);
    if (!gradient_only)
      result.extension->fold(result.on_extension.laplacian, *result.operators.patterns[dim],
                             result.operators.laplacian);
    return result;
  };
  try
  {
    return build(particles);
  }
  catch (const SingularMomentMatrix& singular)
  {
    // Find the smallest ratio, in steps of 0.05, with which every particle can be solved.
    ParticleSet<dim> larger = particles;
    double ratio = settings.smoothing_length_ratio;
    std::ostringstream advice;
    for (unsigned int step = 1; step <= 200; ++step)
    {
      ratio = std::round(20 * settings.smoothing_length_ratio + step) / 20;
      larger.set_smoothing_lengths(ratio);
      try
      {
        build(larger);
        advice << "; a 'Smoothing length ratio' of " << ratio << " would do";
        break;
      }
      catch (const SingularMomentMatrix&)
      {
      }
    }
    if (advice.str().empty())
      advice << "; no 'Smoothing length ratio' up to " << ratio << " would do: use more particles";
    std::ostringstream message;
    message << singular.what() << " with 'Smoothing length ratio' "
            << settings.smoothing_length_ratio << " and " << particles.size() << " particles"
            << advice.str();
    throw InputError(message.str());
  }
}

#define SPHFEM_INSTANTIATE(dim)                                                                    \
  template ParticleMethod<dim>::OwnedRows ParticleMethod<dim>::owned_rows(                         \
      const ParticleSet<dim>&, const Domain<dim>&, const std::array<double, 2 * dim>&,             \
      const ParticlePartition<dim>&, const std::vector<GhostOffset>&) const;                       \
  template ParticleMethod<dim>::Assembled ParticleMethod<dim>::assembled(                          \
      const ParticleSet<dim>&, const Domain<dim>&, const std::array<double, 2 * dim>&, bool, bool) \
      const;
SPHFEM_INSTANTIATE(1)
SPHFEM_INSTANTIATE(2)
SPHFEM_INSTANTIATE(3)
#undef SPHFEM_INSTANTIATE
} // namespace sphfem
