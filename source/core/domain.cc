#include <sphfem/core/boundary_parts.h>
#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/exact_spectrum.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/parameter_file.h>

#include <deal.II/base/numbers.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <cmath>
#include <mutex>
#include <sstream>

namespace sphfem
{
namespace
{
const SelectionTable<Shape>& shape_names()
{
  static const SelectionTable<Shape> names{
      {"box", Shape::box}, {"L-shape", Shape::l_shape}, {"ball", Shape::ball}};
  return names;
}

const char* const face_names[] = {"left", "right", "bottom", "top", "front", "back"};

/// The entries of `subsection Domain` with their defaults: an entry equal to its default is
/// not a choice, which is how a 1D file is told to give its bar in one subsection only.
struct DomainDefaults
{
  static constexpr const char* shape = "box";
  static constexpr const char* edge_lengths = "1";
  static constexpr const char* size = "1";
  static constexpr const char* radius = "1";
  static constexpr const char* boundary = "fixed";
  static constexpr const char* tension = "1";
  static constexpr const char* density = "1";
};

struct BarDefaults
{
  static constexpr const char* length = "1";
  static constexpr const char* axial_stiffness = "1";
  static constexpr const char* linear_density = "1";
  static constexpr const char* end = "fixed";
};

} // namespace

template <int dim>
Domain<dim>::Domain()
  : conditions(2 * dim, BoundaryCondition::fixed)
  , equation(create_equation<dim>("wave"))
{
  edge_lengths.fill(1.0);
}

template <int dim>
double Domain<dim>::wave_speed() const
{
  return equation->reference_speed(*this);
}

template <int dim>
unsigned int Domain<dim>::n_components() const
{
  return equation->n_components();
}

template <int dim>
unsigned int Domain<dim>::n_boundary_parts() const
{
  return shape == Shape::box ? 2 * dim : 1;
}

template <int dim>
std::string Domain<dim>::boundary_part_name(const unsigned int part) const
{
  return shape == Shape::box ? face_names[part] : "boundary";
}

template <int dim>
BoundaryCondition Domain<dim>::condition(const dealii::types::boundary_id part) const
{
  AssertIndexRange(part, conditions.size());
  return conditions[part];
}

template <int dim>
unsigned int Domain<dim>::n_rigid_modes() const
{
  return exact_spectrum().n_rigid_modes();
}

template <int dim>
std::vector<std::pair<dealii::Point<dim>, dealii::Tensor<1, dim>>>
Domain<dim>::boundary_samples(const unsigned int part) const
{
  std::vector<std::pair<dealii::Point<dim>, dealii::Tensor<1, dim>>> samples;
  // A grid of 5 points per direction over [low, high]^dim, the points on the face x_d = value.
  const auto face_grid = [&](const unsigned int d, const double value, const double low,
                             const double high, const dealii::Tensor<1, dim>& normal) {
    for (unsigned int index = 0; index < dealii::Utilities::fixed_power<dim>(5u); ++index)
    {
      dealii::Point<dim> point;
      bool on_face = true;
      for (unsigned int e = 0, rest = index; e < dim; ++e, rest /= 5)
      {
        point[e] = low + (high - low) * (rest % 5) / 4.0;
        on_face = on_face && (e != d || rest % 5 == 0);
      }
      point[d] = value;
      if (on_face && contains(point))
        samples.emplace_back(point, normal);
    }
  };
  switch (shape)
  {
  case Shape::box:
  {
    const unsigned int d = part / 2;
    dealii::Tensor<1, dim> normal;
    normal[d] = part % 2 == 0 ? -1.0 : 1.0;
    for (unsigned int index = 0; index < dealii::Utilities::fixed_power<dim>(3u); ++index)
    {
      dealii::Point<dim> point;
      for (unsigned int e = 0, rest = index; e < dim; ++e, rest /= 3)
        point[e] = edge_lengths[e] * (rest % 3) / 2.0;
      point[d] = part % 2 == 0 ? 0.0 : edge_lengths[d];
      samples.emplace_back(point, normal);
    }
    break;
  }
  case Shape::l_shape:
    // The faces of the cube (-a, a)^d where they bound the L-shape, and the faces of the
    // removed quadrant x > 0, y < 0 (z > 0) inside it.
    for (unsigned int d = 0; d < dim; ++d)
      for (const double side : {-1.0, 1.0})
      {
        dealii::Tensor<1, dim> normal;
        normal[d] = side;
        face_grid(d, side * size, -size, size, normal);
        const double removed_side = d == 1 ? -1.0 : 1.0;
        if (side == removed_side)
        {
          // The face x_d = 0 of the removed quadrant, its normal pointing into it.
          for (unsigned int index = 0; index < dealii::Utilities::fixed_power<dim>(2u); ++index)
          {
            dealii::Point<dim> point;
            for (unsigned int e = 0, rest = index; e < dim; ++e, rest /= 2)
              point[e] = (e == 1 ? -1.0 : 1.0) * size * (rest % 2 == 0 ? 0.25 : 0.75);
            point[d] = 0.0;
            samples.emplace_back(point, normal);
          }
        }
      }
    break;
  case Shape::ball:
    for (unsigned int index = 0; index < dealii::Utilities::fixed_power<dim>(3u); ++index)
    {
      dealii::Tensor<1, dim> direction;
      for (unsigned int e = 0, rest = index; e < dim; ++e, rest /= 3)
        direction[e] = double(rest % 3) - 1.0 + 0.1 * (e + 1);
      direction /= direction.norm();
      samples.emplace_back(dealii::Point<dim>(radius * direction), direction);
    }
    break;
  }
  return samples;
}

template <int dim>
double Domain<dim>::characteristic_length() const
{
  return shape == Shape::box ? edge_lengths[0] : shape == Shape::l_shape ? size : radius;
}

template <int dim>
double Domain<dim>::measure() const
{
  const double pi = dealii::numbers::PI;
  double result = 1.0;
  switch (shape)
  {
  case Shape::box:
    for (const double length : edge_lengths)
      result *= length;
    return result;
  case Shape::l_shape:
    return std::pow(2.0 * size, dim) * (1.0 - std::pow(0.5, dim));
  case Shape::ball:
    return dim == 1   ? 2 * radius
           : dim == 2 ? pi * radius * radius
                      : 4.0 / 3.0 * pi * std::pow(radius, 3);
  }
  return result;
}

template <int dim>
bool Domain<dim>::contains(const dealii::Point<dim>& point) const
{
  const double tolerance = 1e-12 * characteristic_length();
  switch (shape)
  {
  case Shape::box:
    for (unsigned int d = 0; d < dim; ++d)
      if (point[d] < -tolerance || point[d] > edge_lengths[d] + tolerance)
        return false;
    return true;
  case Shape::l_shape:
  {
    bool in_removed_quadrant = true;
    for (unsigned int d = 0; d < dim; ++d)
    {
      if (std::abs(point[d]) > size + tolerance)
        return false;
      // The removed quadrant is x > 0, y < 0 (and z > 0).
      const bool inside = d == 1 ? point[d] < -tolerance : point[d] > tolerance;
      in_removed_quadrant = in_removed_quadrant && inside;
    }
    return !in_removed_quadrant;
  }
  case Shape::ball:
    return point.norm() <= radius + tolerance;
  }
  return false;
}

template <int dim>
std::string Domain<dim>::boundary_description() const
{
  if (dim == 1)
    return to_string(conditions[0]) + "-" + to_string(conditions[1]);
  bool uniform = true;
  for (const BoundaryCondition condition : conditions)
    uniform = uniform && condition == conditions[0];
  if (uniform)
    return to_string(conditions[0]);
  std::string text;
  for (unsigned int part = 0; part < n_boundary_parts(); ++part)
    text += (part ? ", " : "") + boundary_part_name(part) + " " + to_string(conditions[part]);
  return text;
}

template <int dim>
std::string Domain<dim>::description() const
{
  std::ostringstream text;
  if (dim == 1)
  {
    text << "Bar of length " << edge_lengths[0] << ", " << equation->material_description(*this)
         << ", " << boundary_description();
    return text.str();
  }
  switch (shape)
  {
  case Shape::box:
    text << (dim == 2 ? "Rectangle " : "Box ");
    for (unsigned int d = 0; d < dim; ++d)
      text << (d ? " x " : "") << "[0, " << edge_lengths[d] << "]";
    break;
  case Shape::l_shape:
    text << "L-shape (-" << size << ", " << size << ")^" << dim << " minus one "
         << (dim == 2 ? "quadrant" : "octant");
    break;
  case Shape::ball:
    text << (dim == 2 ? "Disc" : "Ball") << " of radius " << radius;
    break;
  }
  text << ", " << equation->material_description(*this) << ", boundary " << boundary_description();
  return text.str();
}

template <int dim>
std::string Domain<dim>::geometry_key() const
{
  std::ostringstream key;
  key.precision(17);
  key << static_cast<int>(shape) << ' ' << size << ' ' << radius;
  for (const double length : edge_lengths)
    key << ' ' << length;
  for (const BoundaryCondition condition : conditions)
    key << ' ' << static_cast<int>(condition);
  key << ' ' << equation->name() << ' ' << tension << ' ' << density;
  for (const auto& [name, value] : equation->expression_constants())
    key << ' ' << name << ' ' << value;
  if (equation->prestressed())
    for (unsigned int a = 0; a < dim; ++a)
      for (unsigned int b = 0; b < dim; ++b)
        key << ' ' << equation->prestress(a, b);
  return key.str();
}

template <int dim>
const ExactSpectrum<dim>& Domain<dim>::exact_spectrum() const
{
  // Configurations computed side by side share their run's domain and fill its cache once.
  static std::mutex filling;
  const std::lock_guard<std::mutex> one_at_a_time(filling);
  if (!spectrum || spectrum_key != geometry_key())
  {
    spectrum_key = geometry_key();
    spectrum = std::make_shared<ExactSpectrum<dim>>(equation->exact_spectrum(*this));
  }
  return *spectrum;
}

template <int dim>
bool Domain<dim>::resolution_is_refinement_level() const
{
  return shape == Shape::ball;
}

template <int dim>
void Domain<dim>::check_resolution(const unsigned int n, const std::string& entry) const
{
  if (shape == Shape::l_shape && (n < 2 || n % 2 != 0))
    throw InputError("entry '" + entry + "' = " + std::to_string(n) +
                     ": an L-shape needs an even number of cells along each side, at least 2");
  if (shape == Shape::ball && n > (dim == 2 ? 10u : 6u))
    throw InputError("entry '" + entry + "' = " + std::to_string(n) +
                     ": a ball is refined at most " + std::to_string(dim == 2 ? 10 : 6) +
                     " times (" + std::string(dim == 2 ? "5 x 4^10" : "7 x 8^6") + " cells)");
  if (shape != Shape::ball && n == 0)
    throw InputError("entry '" + entry + "' = 0: at least one cell is needed");
}

template <int dim>
double Domain<dim>::spacing(const unsigned int n) const
{
  switch (shape)
  {
  case Shape::box:
    return edge_lengths[0] / n;
  case Shape::l_shape:
    return 2.0 * size / n;
  case Shape::ball:
    return 2.0 * radius / (3.0 * std::pow(2.0, n));
  }
  return 0.0;
}

template <int dim>
std::vector<dealii::Point<dim>> Domain<dim>::sample_points() const
{
  std::vector<dealii::Point<dim>> points;
  if (dim == 1)
  {
    for (unsigned int k = 0; k <= 10; ++k)
      points.emplace_back(dealii::Point<dim>::unit_vector(0) * (k * edge_lengths[0] / 10));
    return points;
  }
  dealii::Point<dim> lower, upper;
  for (unsigned int d = 0; d < dim; ++d)
  {
    lower[d] = shape == Shape::box ? 0.0 : shape == Shape::l_shape ? -size : -radius;
    upper[d] = shape == Shape::box ? edge_lengths[d] : -lower[d];
  }
  const unsigned int n = 5;
  for (unsigned int index = 0; index < dealii::Utilities::fixed_power<dim>(n); ++index)
  {
    dealii::Point<dim> point;
    for (unsigned int d = 0, rest = index; d < dim; ++d, rest /= n)
      point[d] = lower[d] + (upper[d] - lower[d]) * (0.1 + 0.8 * (rest % n) / (n - 1.0));
    if (contains(point))
      points.push_back(point);
  }
  return points;
}

template <int dim>
std::map<std::string, double> Domain<dim>::expression_constants() const
{
  std::map<std::string, double> constants = {{"pi", dealii::numbers::PI},
                                             {"L", characteristic_length()},
                                             {"T", tension},
                                             {"EA", tension},
                                             {"rho", density}};
  // The other edges of a box, L_2 and L_3 (a plate's thickness, say).
  if (shape == Shape::box)
    for (unsigned int d = 1; d < dim; ++d)
      constants["L_" + std::to_string(d + 1)] = edge_lengths[d];
  for (const auto& [name, value] : equation->expression_constants())
    constants[name] = value;
  return constants;
}

namespace
{
std::string equation_subsection(const std::string& name)
{
  return "Equation " + name;
}
} // namespace

template <int dim>
void Domain<dim>::declare_parameters(dealii::ParameterHandler& prm)
{
  declare_entry(prm, "Equation", "wave",
                dealii::Patterns::Selection(EquationRegistry<dim>::selection()),
                "The equation of motion of the field every method discretises, its material "
                "entries in 'subsection Equation <name>':" +
                    EquationRegistry<dim>::documentation());
  for (const auto& [name, equation] : EquationRegistry<dim>::entries())
  {
    prm.enter_subsection(equation_subsection(name));
    equation.declare_parameters(prm);
    prm.leave_subsection();
  }
  if (dim == 1)
  {
    prm.enter_subsection("Bar");
    declare_entry(prm, "Length", BarDefaults::length, PositiveDouble(),
                  "Length L of the bar; it occupies [0, L]. (The bar may be given here or, "
                  "as in 2D and 3D, in subsection Domain.)");
    declare_entry(prm, "Axial stiffness", BarDefaults::axial_stiffness, PositiveDouble(),
                  "Axial stiffness EA (Young's modulus times cross-section area).");
    declare_entry(prm, "Linear density", BarDefaults::linear_density, PositiveDouble(),
                  "Mass per unit length rho_L; the wave speed is c = sqrt(EA / rho_L).");
    const char* end_documentation =
        "Condition at this end during free vibration: fixed (u = 0, the unknown is eliminated), "
        "free (zero end force) or periodic (both ends: a ring, its two end nodes merged). A "
        "free-free bar has a rigid-body mode, which spectra report and skip.";
    declare_entry(prm, "Left end", BarDefaults::end, boundary_condition_names().pattern(),
                  end_documentation);
    declare_entry(prm, "Right end", BarDefaults::end, boundary_condition_names().pattern(),
                  end_documentation);
    prm.leave_subsection();
  }

  std::string faces;
  for (unsigned int face = 0; face < 2 * dim; ++face)
    faces += (face ? ", " : "") + std::string(face_names[face]);
  prm.enter_subsection("Domain");
  declare_entry(prm, "Shape", DomainDefaults::shape,
                dim == 1 ? dealii::Patterns::Selection("box") : shape_names().pattern(),
                dim == 1 ? "box: the interval [0, L]."
                         : "box: [0, L_1] x ... x [0, L_d] ('Edge lengths'); L-shape: (-a, a)^d "
                           "minus the quadrant (octant) x > 0, y < 0 (z > 0), a = 'Size'; ball: "
                           "the disc or ball of 'Radius' about the origin, its boundary curved "
                           "(a spherical manifold, followed by refinement and by a mapping of "
                           "the elements' degree).");
  declare_entry(prm, "Edge lengths", DomainDefaults::edge_lengths,
                dealii::Patterns::List(PositiveDouble(), 1, dim),
                dim == 1 ? "box: its length L."
                         : "box: the edge lengths L_1, ..., L_d, or one length for all edges.");
  if (dim > 1)
  {
    declare_entry(prm, "Size", DomainDefaults::size, PositiveDouble(),
                  "L-shape: the half side a of the square (cube) (-a, a)^d.");
    declare_entry(prm, "Radius", DomainDefaults::radius, PositiveDouble(), "ball: the radius R.");
  }
  declare_entry(prm, "Boundary", DomainDefaults::boundary, dealii::Patterns::Anything(),
                "Condition of the boundary during free vibration: fixed (u = 0, its unknowns "
                "eliminated), free (zero traction), roller (elasticity: u . n = 0 and zero "
                "tangential traction, the normal component eliminated) or periodic (a box's "
                "opposite faces both periodic: their unknowns merged). One condition for the "
                "whole boundary, or for a box per face, 'part: condition' separated by commas, "
                "e.g. 'left: fixed, right: free' (faces not named are fixed). The parts of a box "
                "are " +
                    faces +
                    " (x = 0, x = L_1, y = 0, y = L_2, z = 0, z = L_3); the L-shape and the "
                    "ball have one part, boundary. The rigid-body modes the boundary leaves "
                    "(a scalar field's constant; a solid's translations and rotations) are "
                    "counted, reported and skipped by spectra.");
  declare_entry(prm, "Tension", DomainDefaults::tension, PositiveDouble(),
                "T of -T lap u = rho omega^2 u (the axial stiffness EA of a bar).");
  declare_entry(prm, "Density", DomainDefaults::density, PositiveDouble(),
                "rho, mass per unit length, area or volume; the wave speed is c = sqrt(T / rho).");
  prm.leave_subsection();
}

namespace
{
/// The names of the entries of `subsection` whose values differ from `defaults`.
std::vector<std::string>
changed_entries(dealii::ParameterHandler& prm,
                const std::string& subsection,
                const std::vector<std::pair<std::string, std::string>>& defaults)
{
  std::vector<std::string> changed;
  prm.enter_subsection(subsection);
  for (const auto& [entry, value] : defaults)
    if (prm.get(entry) != value)
      changed.push_back("'" + subsection + "/" + entry + "'");
  prm.leave_subsection();
  return changed;
}
} // namespace

namespace
{
/// InputError unless each face of a box is periodic exactly when its opposite face is, and
/// nothing but a box has a periodic part.
template <int dim>
void check_periodic_pairs(const Domain<dim>& domain, const std::string& entry)
{
  for (unsigned int part = 0; part < domain.n_boundary_parts(); ++part)
  {
    if (domain.condition(part) != BoundaryCondition::periodic)
      continue;
    if (domain.shape != Shape::box)
      throw InputError("entry '" + entry +
                       "': periodic identifies opposite faces of a box; this domain's boundary "
                       "is one curved part");
    const unsigned int opposite = part ^ 1u;
    if (domain.condition(opposite) != BoundaryCondition::periodic)
      throw InputError("entry '" + entry + "': part '" + domain.boundary_part_name(part) +
                       "' is periodic but its opposite face '" +
                       domain.boundary_part_name(opposite) + "' is " +
                       to_string(domain.condition(opposite)) + ": a periodic pair needs both");
  }
}

/// Reads `set Equation` and its subsection; InputError for material entries of another
/// equation, which would otherwise be ignored.
template <int dim>
std::shared_ptr<const Equation<dim>> read_equation(dealii::ParameterHandler& prm)
{
  const std::string name = prm.get("Equation");
  for (const auto& [other, entry] : EquationRegistry<dim>::entries())
    if (other != name)
    {
      const auto changed = entries_changed_from_defaults(prm, {equation_subsection(other)});
      if (!changed.empty())
        throw InputError("entry " + changed.front() + " belongs to the " + other +
                         " equation, and 'Equation' is " + name);
    }
  std::shared_ptr<Equation<dim>> equation = EquationRegistry<dim>::find(name)->create();
  prm.enter_subsection(equation_subsection(name));
  try
  {
    equation->parse_parameters(prm);
  }
  catch (const InputError& error)
  {
    throw InputError("subsection '" + equation_subsection(name) + "': " + error.what());
  }
  prm.leave_subsection();
  return equation;
}
} // namespace

template <int dim>
Domain<dim> Domain<dim>::from_parameters(dealii::ParameterHandler& prm)
{
  Domain<dim> domain;
  domain.equation = read_equation<dim>(prm);
  const auto checked = [](Domain<dim> read, const std::string& boundary_entry) {
    check_periodic_pairs(read, boundary_entry);
    read.equation->check(read);
    return read;
  };
  std::vector<std::pair<std::string, std::string>> domain_defaults = {
      {"Shape", DomainDefaults::shape},
      {"Edge lengths", DomainDefaults::edge_lengths},
      {"Boundary", DomainDefaults::boundary},
      {"Tension", DomainDefaults::tension},
      {"Density", DomainDefaults::density}};
  if (dim == 1)
  {
    const auto bar = changed_entries(prm, "Bar",
                                     {{"Length", BarDefaults::length},
                                      {"Axial stiffness", BarDefaults::axial_stiffness},
                                      {"Linear density", BarDefaults::linear_density},
                                      {"Left end", BarDefaults::end},
                                      {"Right end", BarDefaults::end}});
    const auto general = changed_entries(prm, "Domain", domain_defaults);
    if (!bar.empty() && !general.empty())
      throw InputError("entries " + bar.front() + " and " + general.front() +
                       " both describe the bar; give it either in subsection 'Bar' or in "
                       "subsection 'Domain'");
    if (!bar.empty() || general.empty())
    {
      prm.enter_subsection("Bar");
      domain.edge_lengths[0] = prm.get_double("Length");
      domain.tension = prm.get_double("Axial stiffness");
      domain.density = prm.get_double("Linear density");
      domain.conditions = {boundary_condition_names().value(prm.get("Left end")),
                           boundary_condition_names().value(prm.get("Right end"))};
      prm.leave_subsection();
      return checked(domain, "Bar/Left end");
    }
  }

  prm.enter_subsection("Domain");
  domain.shape = shape_names().value(prm.get("Shape"));
  const auto lengths = dealii::Utilities::split_string_list(prm.get("Edge lengths"));
  if (lengths.size() != 1 && lengths.size() != dim)
    throw InputError("entry 'Domain/Edge lengths' = '" + prm.get("Edge lengths") + "' gives " +
                     std::to_string(lengths.size()) + " lengths; give " + std::to_string(dim) +
                     " or one for every edge");
  for (unsigned int d = 0; d < dim; ++d)
    domain.edge_lengths[d] =
        dealii::Utilities::string_to_double(lengths[lengths.size() == 1 ? 0 : d]);
  if (dim > 1)
  {
    domain.size = prm.get_double("Size");
    domain.radius = prm.get_double("Radius");
  }
  domain.tension = prm.get_double("Tension");
  domain.density = prm.get_double("Density");
  const std::string tension = prm.get("Tension");
  const std::string boundary = prm.get("Boundary");
  prm.leave_subsection();

  // An entry of another shape is a mistake, not something to ignore silently.
  const auto misplaced = [&](const std::string& entry, const std::string& default_value,
                             const char* shapes) {
    prm.enter_subsection("Domain");
    const std::string value = prm.get(entry);
    prm.leave_subsection();
    if (value != default_value)
      throw InputError("entry 'Domain/" + entry + "' = '" + value + "' applies to " + shapes +
                       " only, and 'Domain/Shape' is " + shape_names().name(domain.shape));
  };
  if (domain.shape != Shape::box)
    misplaced("Edge lengths", DomainDefaults::edge_lengths, "a box");
  if (dim > 1 && domain.shape != Shape::l_shape)
    misplaced("Size", DomainDefaults::size, "an L-shape");
  if (dim > 1 && domain.shape != Shape::ball)
    misplaced("Radius", DomainDefaults::radius, "a ball");

  std::vector<std::string> parts;
  for (unsigned int part = 0; part < domain.n_boundary_parts(); ++part)
    parts.push_back(domain.boundary_part_name(part));
  domain.conditions = parse_boundary_parts("Domain/Boundary", boundary, parts,
                                           boundary_condition_names(), BoundaryCondition::fixed);
  if (domain.equation->name() != "wave" && tension != DomainDefaults::tension)
    throw InputError("entry 'Domain/Tension' = " + tension +
                     " is the wave equation's material, and 'Equation' is " +
                     domain.equation->name() + ": give its material in subsection 'Equation " +
                     domain.equation->name() + "'");
  return checked(domain, "Domain/Boundary");
}

template class Domain<1>;
template class Domain<2>;
template class Domain<3>;
} // namespace sphfem
