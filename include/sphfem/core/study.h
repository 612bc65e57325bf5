#pragma once

#include <sphfem/core/registry.h>
#include <sphfem/core/result_file.h>

#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
}

namespace sphfem
{
template <int dim>
struct RunDescription;
class RunLog;

/// What a study hands back: its files (tables, gnuplot scripts, VTU), which of them are
/// scripts to render, and its section of summary.md.
struct StudyOutput
{
  std::vector<ResultFile> files;
  /// Names of the gnuplot scripts among `files`; each renders <name>.svg and <name>.png.
  std::vector<std::string> plots;
  /// Markdown, starting with a level-2 heading.
  std::string summary;

  /// Appends `more` to `files`, its gnuplot scripts (<name>.gp) to `plots`.
  void add_files(const std::vector<ResultFile>& more);
};

/// What a user asks for with `set Study = ...`: runs every method configuration of the run
/// on the domain and returns its tables. A study never asks which methods it holds, and names
/// the dimension only where a plot names axes. A study is one class template with a static
/// declare_parameters(ParameterHandler&) (its entries live in `subsection Study <name>`), in
/// one file with one SPHFEM_REGISTER_STUDY line.
template <int dim>
class Study
{
public:
  virtual ~Study() = default;

  /// Studies without entries of their own need not override it.
  virtual void parse_parameters(dealii::ParameterHandler& prm);

  /// Checks everything the study will need (expressions, resolutions the domain can mesh)
  /// before any study runs, so that a mistake is reported before minutes of work; throws
  /// InputError naming the entry.
  virtual void check(const RunDescription<dim>& run) const;

  /// Whether the study's results mean what they say about a pre-stressed body (spectra do; a
  /// static load or a transient about a stress that no load holds does not).
  virtual bool takes_prestress() const { return false; }

  virtual StudyOutput run(const RunDescription<dim>& run, RunLog& log) const = 0;
};

template <int dim>
using StudyRegistry = Registry<Study<dim>>;
extern template class Registry<Study<1>>;
extern template class Registry<Study<2>>;
extern template class Registry<Study<3>>;
} // namespace sphfem

/// The line that makes a study, a class template Plugin<dim>, selectable by `set Study = name`
/// in every dimension.
#define SPHFEM_REGISTER_STUDY(Plugin, name, description)                                           \
  SPHFEM_REGISTER_PLUGIN_IN(::sphfem::Study<1>, Plugin<1>, Plugin##_1d, name, description)         \
  SPHFEM_REGISTER_PLUGIN_IN(::sphfem::Study<2>, Plugin<2>, Plugin##_2d, name, description)         \
  SPHFEM_REGISTER_PLUGIN_IN(::sphfem::Study<3>, Plugin<3>, Plugin##_3d, name, description)
