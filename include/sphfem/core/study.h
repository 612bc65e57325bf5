#pragma once

#include <sphfem/core/registry.h>

#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
}

namespace sphfem
{
struct RunDescription;
class RunLog;

/// A file a study produces, held in memory until the whole run has succeeded.
struct ResultFile
{
  std::string name;
  std::string content;
};

/// What a study hands back: its files (tables and gnuplot scripts), which of them are
/// scripts to render, and its section of summary.md.
struct StudyOutput
{
  std::vector<ResultFile> files;
  /// Names of the gnuplot scripts among `files`; each renders <name>.svg and <name>.png.
  std::vector<std::string> plots;
  /// Markdown, starting with a level-2 heading.
  std::string summary;
};

/// What a user asks for with `set Study = ...`: runs every method configuration of the run
/// on the bar and returns its tables. A study never asks which methods it holds.
/// A study is one class with a static declare_parameters(ParameterHandler&) (its entries live
/// in `subsection Study <name>`), in one file with one SPHFEM_REGISTER_STUDY line.
class Study
{
public:
  virtual ~Study() = default;

  virtual void parse_parameters(dealii::ParameterHandler& prm) = 0;

  virtual StudyOutput run(const RunDescription& run, RunLog& log) const = 0;
};

using StudyRegistry = Registry<Study>;
extern template class Registry<Study>;
} // namespace sphfem

/// The one line that makes a study selectable by `set Study = name`.
#define SPHFEM_REGISTER_STUDY(Plugin, name, description)                                           \
  SPHFEM_REGISTER_PLUGIN(::sphfem::Study, Plugin, name, description)
