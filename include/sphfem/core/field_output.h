#pragma once

#include <sphfem/core/result_file.h>

#include <string>
#include <vector>

namespace sphfem
{
/// One field at the unknowns of a discrete problem: a value per unknown, in their order.
struct Field
{
  std::string name;
  std::vector<double> values;
  /// The title of its panel in a picture, if other than the name.
  std::string caption = {};
};

/// Writes fields given at the unknowns of a discrete problem as VTU for ParaView: what the
/// unknowns are (the nodes of a mesh, particles) is the method's business.
template <int dim>
class FieldOutput
{
public:
  virtual ~FieldOutput() = default;

  /// `name`.vtu, or under MPI one `name`-<rank>.vtu per rank (gathered here) and `name`.pvtu.
  /// Called on every rank; the files are complete on rank 0.
  virtual std::vector<ResultFile> vtu(const std::string& name,
                                      const std::vector<Field>& fields) const = 0;
};
} // namespace sphfem
