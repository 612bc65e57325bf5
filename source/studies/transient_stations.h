#pragma once

#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/domain.h>
#include <sphfem/studies/transient_run.h>

#include <string>
#include <vector>

namespace sphfem
{
/// The points of the transient study's 'Stations' (`text`: points separated by ';', each its
/// coordinates separated by spaces); empty text: the centres of the faces x = L and x = 0.
/// Throws InputError for a malformed point or one outside the domain.
template <int dim>
std::vector<dealii::Point<dim>> parse_stations(const std::string& text, const Domain<dim>& domain);

/// The index of the station with the smallest x.
template <int dim>
unsigned int nearest_to_the_fixed_end(const std::vector<dealii::Point<dim>>& points);

/// Places `points` on `problem` in `setup`: each station's field is the method's at the point
/// itself where it evaluates its field anywhere, else the value of the nearest unknown (of
/// `component` for a vector field); its strain that of the nearest strain point. Throws
/// InputError if no unknown holds `component`.
template <int dim>
void place_stations(const DiscreteProblem<dim>& problem,
                    const std::vector<dealii::Point<dim>>& points,
                    unsigned int component,
                    TransientSetup<dim>& setup);
} // namespace sphfem
