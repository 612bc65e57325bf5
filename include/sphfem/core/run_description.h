#pragma once

#include <sphfem/core/domain.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/method.h>
#include <sphfem/core/run_sweep.h>
#include <sphfem/core/selection_table.h>
#include <sphfem/core/static_problem.h>
#include <sphfem/core/study.h>

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace sphfem
{
/// One labelled method configuration of a parameter file: `subsection Method <label>`, or one
/// configuration of the product its `Sweep` expands into.
template <int dim>
struct MethodConfiguration
{
  /// The label in `Methods`, or for a swept configuration "<label>[h=1.5;kernel=...]".
  std::string label;
  std::string kind;
  std::unique_ptr<Method<dim>> method;
  /// The label in `Methods` the configuration comes from.
  std::string base_label;
  /// (entry, value) of every entry its sweep sets; empty if it is not swept.
  std::vector<std::pair<std::string, std::string>> swept;
  /// Its value of every entry of RunDescription::swept_entries, "" where its kind has none.
  std::vector<std::string> swept_entry_values;
};

/// A configuration of a sweep that its method's checks refused, with `Skip invalid
/// combinations` set.
struct SkippedConfiguration
{
  std::string label;
  std::string reason;
};

/// One study of the `Study` list, with its entries from `subsection Study <name>`.
template <int dim>
struct StudyConfiguration
{
  std::string name;
  std::unique_ptr<Study<dim>> study;
};

/// The `Dimension` a parameter file sets, 1 if it sets none; the first thing read, since
/// every other entry is declared for one dimension. Throws InputError.
unsigned int read_dimension(const std::string& filename);

/// Everything a parameter file asks for in `dim` dimensions, read and checked before
/// anything runs.
///
/// Method configurations are read in three passes of the same file: the first reads the
/// `Methods` list of labels, the second the `Kind` of each label, the third declares each
/// configuration with its kind's entries and reads the whole file strictly, so that every
/// misspelled entry or subsection is reported. A `subsection Method <label>` whose label is
/// not in `Methods` is switched off: it is ignored, with a notice. A configuration with a
/// `Sweep` becomes the configurations of its product, each parsed and checked as one of its own.
/// `Parallel configurations`: whether independent configurations may be computed side by
/// side (threads, or whole configurations on the MPI ranks).
enum class ParallelConfigurations
{
  /// When a configuration is swept.
  automatic,
  always,
  never
};

/// "auto", "true" and "false".
const SelectionTable<ParallelConfigurations>& parallel_configurations_names();

template <int dim>
struct RunDescription
{
  std::string parameter_file;
  std::string output_directory;
  bool overwrite = false;
  std::vector<StudyConfiguration<dim>> studies;
  Domain<dim> domain;
  StaticProblem<dim> static_problem;
  std::vector<MethodConfiguration<dim>> methods;
  /// Every entry that a method configuration sweeps, in the order of first appearance: each is a
  /// column of the CSV files (method_sweep.h's swept_column).
  std::vector<std::string> swept_entries;
  /// Configurations of sweeps refused by their method's checks, when `Skip invalid
  /// combinations` is set.
  std::vector<SkippedConfiguration> skipped;
  /// `Skip invalid combinations`: a study may also skip a configuration of a sweep that fails
  /// as bad input while it is computed (a moment matrix found singular), listing it.
  bool skip_invalid_combinations = false;
  /// `Parallel configurations`.
  ParallelConfigurations parallel_configurations = ParallelConfigurations::automatic;
  /// Labels of the method subsections that are not in `Methods`.
  std::vector<std::string> ignored_labels;
  /// The runs of the sweeps of entries outside the method subsections (the `Sweep` of the
  /// domain, the bar, the equation or a study), when this describes the file as a whole: each
  /// point is read with from_file(filename, &point) and runs on its own. Empty: no such sweep,
  /// and this is the run.
  std::vector<RunSweepPoint> run_points;
  /// For the run of one such point: its label and values, the values a column of every CSV
  /// beside those of the method sweeps.
  std::optional<RunSweepPoint> point;
  /// The parameters actually used, as print_parameters writes them (parameters.prm).
  std::string parameters_prm;
  /// The same in deal.II's JSON style.
  std::string parameters_json;

  /// Throws InputError naming the file and the entry for anything wrong in it, including what
  /// each study's and method's check() finds. A file that sweeps entries outside the method
  /// subsections gives its `run_points` and output directory alone; `point`, one of them, gives
  /// that run, its swept entries set and its results in a subdirectory named by its label.
  static RunDescription from_file(const std::string& filename,
                                  const RunSweepPoint* point = nullptr);

  /// Checks resolution `n` of a study's entry `entry` against the domain and against every
  /// method configuration; throws InputError naming the configuration.
  void check_resolution(unsigned int n, const std::string& entry) const;

  /// Every parameter with its documentation, default and allowed values, with one method
  /// configuration per kind registered in `dim` dimensions (labelled by the kind's name).
  /// `json` selects deal.II's JSON style instead of the prm style.
  static void print_template(std::ostream& out, bool json);
};

/// Runs `work` for one method configuration; an InputError it throws (a particle whose
/// moment matrix cannot be solved, say) is passed on naming the file and the configuration.
template <int dim, typename Work>
auto for_configuration(const RunDescription<dim>& run,
                       const MethodConfiguration<dim>& configuration,
                       Work&& work) -> decltype(work())
{
  try
  {
    return work();
  }
  catch (const InputError& error)
  {
    throw InputError(run.parameter_file + ": subsection 'Method " + configuration.label +
                     "': " + error.what());
  }
}
} // namespace sphfem
