#pragma once

#include <string>
#include <utility>
#include <vector>

namespace sphfem
{
/// One entry of a method configuration's `Sweep`: the values it takes, in the order given.
struct SweptEntry
{
  /// The entry's name in the method's subsection, e.g. "Smoothing length ratio".
  std::string entry;
  /// Its name in the expanded labels: given by 'as', else the entry's name in lower case with
  /// '-' for spaces.
  std::string short_name;
  std::vector<std::string> values;
};

/// One configuration of the Cartesian product of a sweep.
struct SweepPoint
{
  /// "<base>[<short>=<value>;...]", in the order of the sweep.
  std::string label;
  /// (entry, value) for every swept entry.
  std::vector<std::pair<std::string, std::string>> values;
};

/// Reads the `Sweep` entry of a method subsection:
/// "Entry [as short]: value, value, ...; Entry [as short]: value, ...". Empty text is no sweep.
/// Throws InputError, naming the part at fault, for a missing ':', an empty value list, an entry
/// or a short name given twice, a value listed twice (its labels would collide), and characters
/// that labels and CSV fields cannot hold.
std::vector<SweptEntry> parse_sweep(const std::string& text);

/// The number of configurations `sweep` expands into (1 for no sweep), at most the largest
/// std::size_t.
std::size_t sweep_size(const std::vector<SweptEntry>& sweep);

/// The Cartesian product, the first entry varying slowest, as nested loops written in the
/// order of the sweep.
std::vector<SweepPoint> expand_sweep(const std::string& base_label,
                                     const std::vector<SweptEntry>& sweep);

/// The CSV column that holds an entry's value for every configuration: the entry's name in
/// lower case with '_' for spaces ("Smoothing length ratio" -> smoothing_length_ratio).
std::string swept_column(const std::string& entry);
} // namespace sphfem
