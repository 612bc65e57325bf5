#include <sphfem/core/domain.h>
#include <sphfem/core/expression.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/one_line_message.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/point.h>
#include <deal.II/base/utilities.h>

#include <cmath>
#include <iostream>
#include <mutex>
#include <sstream>

namespace sphfem
{
namespace
{
/// Keeps std::cerr quiet while it lives: deal.II's FunctionParser prints muparser's diagnosis
/// there before throwing, and the user is to get one line. One at a time: two that overlapped
/// in two threads would leave std::cerr writing into the buffer of the one gone first. (What
/// another thread writes to std::cerr meanwhile is lost; a study's tasks write nothing there.)
class QuietStandardError
{
public:
  QuietStandardError()
    : one_at_a_time(mutex)
    , saved(std::cerr.rdbuf(discarded.rdbuf()))
  {
  }
  ~QuietStandardError() { std::cerr.rdbuf(saved); }

private:
  static inline std::mutex mutex;
  std::lock_guard<std::mutex> one_at_a_time;
  std::ostringstream discarded;
  std::streambuf* saved;
};

template <int dim>
std::string variables()
{
  return dim == 1 ? "x" : dim == 2 ? "x,y" : "x,y,z";
}

template <int dim>
std::string variable_list()
{
  return dim == 1 ? "x" : dim == 2 ? "x, y" : "x, y, z";
}

/// Where an expression is first evaluated: the middle of the bar in 1D, a point inside the
/// domain otherwise.
template <int dim>
dealii::Point<dim> probe_point(const Domain<dim>& domain)
{
  if (dim == 1)
    return dealii::Point<dim>::unit_vector(0) * (0.5 * domain.edge_lengths[0]);
  return domain.sample_points().front();
}
} // namespace

template <int dim>
std::unique_ptr<dealii::Function<dim, double>> parse_expression(const std::string& expression,
                                                                const Domain<dim>& domain,
                                                                const std::string& entry,
                                                                const unsigned int n_components,
                                                                const bool time_dependent)
{
  const std::string time = time_dependent ? ", t" : "";
  std::string constants_list;
  for (const auto& [name, value] : domain.expression_constants())
    constants_list += ", " + name;
  const std::string allowed =
      "allowed: muparser syntax with " + variable_list<dim>() + time + constants_list +
      (n_components > 1 ? "; " + std::to_string(n_components) + " expressions separated by ';'"
                        : std::string());
  const auto parts = dealii::Utilities::split_string_list(expression, ';');
  if (parts.size() != n_components)
    throw InputError("entry '" + entry + "' = '" + expression + "' has " +
                     std::to_string(parts.size()) + " expressions, not " +
                     std::to_string(n_components) + " (" + allowed + ")");

  auto function = std::make_unique<dealii::FunctionParser<dim>>(n_components);
  std::string problem;
  try
  {
    const QuietStandardError quiet;
    function->initialize(variables<dim>() + (time_dependent ? ",t" : ""), expression,
                         domain.expression_constants(), time_dependent);
    // muparser reports some mistakes (an unknown name, a missing operand) only on evaluation.
    for (unsigned int component = 0; component < n_components; ++component)
    {
      const double value = function->value(probe_point(domain), component);
      if (!std::isfinite(value))
        problem = "evaluates to " + std::to_string(value) +
                  (dim == 1 ? std::string(" at x = L/2") : std::string(" inside the domain"));
    }
  }
  catch (const dealii::ExceptionBase& error)
  {
    // deal.II's ExcParseError reads "Parsing Error at Column <code>. The parser said: ...".
    problem = one_line(error);
    const std::string said = "The parser said: ";
    if (problem.find(said) != std::string::npos)
      problem = problem.substr(problem.find(said) + said.size());
  }
  if (!problem.empty())
    throw InputError("entry '" + entry + "' = '" + expression + "' is not a function of " +
                     variable_list<dim>() + time + " (" + allowed + "): " + problem);
  return function;
}

template <int dim>
void check_gradient(const dealii::Function<dim, double>& f,
                    const dealii::Function<dim, double>& gradient,
                    const Domain<dim>& domain,
                    const std::string& f_entry,
                    const std::string& gradient_entry)
{
  const double step = 1e-3 * domain.characteristic_length();
  const char* const names[] = {"x", "y", "z"};
  const bool vector = f.n_components > 1;
  for (const dealii::Point<dim>& x : domain.sample_points())
    for (unsigned int a = 0; a < f.n_components; ++a)
      for (unsigned int d = 0; d < dim; ++d)
      {
        const auto at = [&](const double offset) {
          return f.value(x + offset * dealii::Point<dim>::unit_vector(d), a);
        };
        const double difference =
            (8 * (at(step) - at(-step)) - (at(2 * step) - at(-2 * step))) / (12 * step);
        const double given = gradient.value(x, a * dim + d);
        if (std::abs(given - difference) > 1e-6 * (1 + std::abs(difference)))
        {
          std::ostringstream message;
          message << "entry '" << gradient_entry << "' is not the "
                  << (dim == 1 ? "derivative" : "gradient") << " of '" << f_entry << "': at "
                  << (dim == 1 ? "x = " : "(") << x << (dim == 1 ? "" : ")") << " it";
          if (vector)
            message << "s component " << a * dim + d + 1 << " (d u_" << names[a] << " / d"
                    << names[d] << ")";
          else if (dim > 1)
            message << "s d/d" << names[d] << " component";
          message << " is " << given << ", the derivative is " << difference;
          throw InputError(message.str());
        }
      }
}

template <int dim>
void check_load(const dealii::Function<dim, double>& load,
                const dealii::Function<dim, double>& gradient,
                const std::function<double(unsigned int, unsigned int, unsigned int, unsigned int)>&
                    coefficient,
                const double scale,
                const Domain<dim>& domain,
                const std::string& load_entry,
                const std::string& gradient_entry)
{
  const unsigned int n = load.n_components;
  const double step = 1e-3 * domain.characteristic_length();
  const char* const names[] = {"x", "y", "z"};
  // sigma_aj over the scale at a point, from the gradient.
  const auto stress = [&](const dealii::Point<dim>& x, const unsigned int a, const unsigned int j) {
    double sigma = 0.0;
    for (unsigned int b = 0; b < n; ++b)
      for (unsigned int l = 0; l < dim; ++l)
        sigma += coefficient(a, j, b, l) * gradient.value(x, b * dim + l);
    return sigma;
  };
  for (const dealii::Point<dim>& x : domain.sample_points())
    for (unsigned int a = 0; a < n; ++a)
    {
      double divergence = 0.0, size = 0.0;
      for (unsigned int j = 0; j < dim; ++j)
      {
        const auto at = [&](const double offset) {
          return stress(x + offset * dealii::Point<dim>::unit_vector(j), a, j);
        };
        divergence += (8 * (at(step) - at(-step)) - (at(2 * step) - at(-2 * step))) / (12 * step);
        size += std::abs(at(0.0)) / domain.characteristic_length();
      }
      const double expected = -scale * divergence, given = load.value(x, a);
      if (std::abs(given - expected) > 1e-5 * (std::abs(expected) + scale * size))
      {
        std::ostringstream message;
        message << "entry '" << load_entry << "' is not -div sigma of '" << gradient_entry
                << "': at (" << x << ") its " << names[a] << " component is " << given
                << ", -div sigma is " << expected;
        throw InputError(message.str());
      }
    }
}

template <int dim>
void check_divergence(const dealii::Function<dim, double>& field,
                      const dealii::Function<dim, double>& divergence,
                      const Domain<dim>& domain,
                      const std::string& field_entry,
                      const std::string& divergence_entry)
{
  const double step = 1e-3 * domain.characteristic_length();
  for (const dealii::Point<dim>& x : domain.sample_points())
  {
    double difference = 0.0;
    for (unsigned int d = 0; d < dim; ++d)
    {
      const auto at = [&](const double offset) {
        return field.value(x + offset * dealii::Point<dim>::unit_vector(d), d);
      };
      difference += (8 * (at(step) - at(-step)) - (at(2 * step) - at(-2 * step))) / (12 * step);
    }
    const double given = divergence.value(x);
    if (std::abs(given - difference) > 1e-6 * (1 + std::abs(difference)))
    {
      std::ostringstream message;
      message << "entry '" << divergence_entry << "' is not the divergence of '" << field_entry
              << "': at (" << x << ") it is " << given << ", the divergence is " << difference;
      throw InputError(message.str());
    }
  }
}

#define SPHFEM_INSTANTIATE(dim)                                                                    \
  template std::unique_ptr<dealii::Function<dim, double>> parse_expression(                        \
      const std::string&, const Domain<dim>&, const std::string&, unsigned int, bool);             \
  template void check_gradient(const dealii::Function<dim, double>&,                               \
                               const dealii::Function<dim, double>&, const Domain<dim>&,           \
                               const std::string&, const std::string&);                            \
  template void check_load(                                                                        \
      const dealii::Function<dim, double>&, const dealii::Function<dim, double>&,                  \
      const std::function<double(unsigned int, unsigned int, unsigned int, unsigned int)>&,        \
      double, const Domain<dim>&, const std::string&, const std::string&);                         \
  template void check_divergence(const dealii::Function<dim, double>&,                             \
                                 const dealii::Function<dim, double>&, const Domain<dim>&,         \
                                 const std::string&, const std::string&);
SPHFEM_INSTANTIATE(1)
SPHFEM_INSTANTIATE(2)
SPHFEM_INSTANTIATE(3)
#undef SPHFEM_INSTANTIATE
} // namespace sphfem
