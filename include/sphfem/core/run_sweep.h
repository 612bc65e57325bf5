#pragma once

#include <sphfem/core/method_sweep.h>

#include <string>
#include <vector>

namespace sphfem
{
/// An entry of the domain, the bar, the equation or a study that the `Sweep` of its subsection
/// names: each of its values is a run of its own, on its own domain.
struct RunSweptEntry
{
  /// The subsection, e.g. "Domain" or "Study spectrum".
  std::string subsection;
  SweptEntry swept;
};

/// One run of the Cartesian product of the sweeps outside the method subsections.
struct RunSweepPoint
{
  /// "<short>=<value>,<short>=<value>": the name of its directory in the output directory.
  std::string label;
  struct Value
  {
    std::string subsection, entry, value;
  };
  std::vector<Value> values;
};

/// The product of `entries`, the first varying slowest. Throws InputError for a value that a
/// directory name cannot hold ('/', or '.' and '..' alone) and for two entries with one name in
/// the labels or one CSV column.
std::vector<RunSweepPoint> expand_run_sweep(const std::vector<RunSweptEntry>& entries);
} // namespace sphfem
