#include <sphfem/core/input_error.h>
#include <sphfem/core/run_sweep.h>

#include <set>

namespace sphfem
{
std::vector<RunSweepPoint> expand_run_sweep(const std::vector<RunSweptEntry>& entries)
{
  std::set<std::string> short_names, columns;
  std::vector<SweptEntry> sweep;
  for (const auto& [subsection, swept] : entries)
  {
    const std::string where =
        "subsection '" + subsection + "': entry 'Sweep', '" + swept.entry + "': ";
    if (!short_names.insert(swept.short_name).second)
      throw InputError(where + "its name in the labels, '" + swept.short_name +
                       "', is that of an entry swept in another subsection; give it another "
                       "with '" +
                       swept.entry + " as <name>'");
    if (!columns.insert(swept_column(swept.entry)).second)
      throw InputError(where + "an entry of that name is swept in another subsection too; their "
                               "CSV columns would be one");
    for (const auto& value : swept.values)
      if (value.find('/') != std::string::npos || value == "." || value == "..")
        throw InputError(where + "value '" + value +
                         "' cannot be part of the name of the run's directory");
    sweep.push_back(swept);
  }
  std::vector<RunSweepPoint> points;
  for (const auto& point : expand_sweep("", sweep))
  {
    RunSweepPoint run;
    for (std::size_t e = 0; e < entries.size(); ++e)
    {
      const auto& [entry, value] = point.values[e];
      run.label += (e ? "," : "") + entries[e].swept.short_name + "=" + value;
      run.values.push_back({entries[e].subsection, entry, value});
    }
    points.push_back(std::move(run));
  }
  return points;
}
} // namespace sphfem
