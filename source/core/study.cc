#include <sphfem/core/study.h>

namespace sphfem
{
template <int dim>
void Study<dim>::parse_parameters(dealii::ParameterHandler&)
{
}

template <int dim>
void Study<dim>::check(const RunDescription<dim>&) const
{
}

template class Study<1>;
template class Study<2>;
template class Study<3>;
void StudyOutput::add_files(const std::vector<ResultFile>& more)
{
  const std::string script = ".gp";
  for (const ResultFile& file : more)
  {
    files.push_back(file);
    if (file.name.size() > script.size() &&
        file.name.compare(file.name.size() - script.size(), script.size(), script) == 0)
      plots.push_back(file.name.substr(0, file.name.size() - script.size()));
  }
}
} // namespace sphfem
