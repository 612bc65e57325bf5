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
} // namespace sphfem
