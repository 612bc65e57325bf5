#pragma once

#include <string>

namespace dealii
{
class ParameterHandler;
}

namespace sphfem
{
/// Reads `filename` (.prm, or .json) into `prm`. With `skip_undefined`, entries and
/// subsections that `prm` does not declare are ignored (the first passes of the two-pass
/// reading of method configurations). Throws InputError with one line naming the file, the
/// line or entry and what is allowed.
void read_parameter_file(dealii::ParameterHandler& prm,
                         const std::string& filename,
                         bool skip_undefined);

/// The entries of `prm` as an annotated JSON tree (deal.II's ParameterHandler::JSON style).
std::string declared_parameters_as_json(const dealii::ParameterHandler& prm);
} // namespace sphfem
