#include <sphfem/core/input_error.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/sph/particle_method.h>
#include <sphfem/sph/projection.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <regex>

namespace sphfem
{
Eigen::VectorXd ProjectionFunction::values(const Neighbourhood& neighbourhood) const
{
  const Eigen::VectorXd& kernel = derivative == 0   ? neighbourhood.value
                                  : derivative == 1 ? neighbourhood.first_derivative
                                                    : neighbourhood.second_derivative;
  const Eigen::ArrayXd q = neighbourhood.r.array() / neighbourhood.h;
  return (signed_power ? q : q.abs()).pow(power) * kernel.array();
}

std::string ProjectionFunction::name() const
{
  const std::string q = signed_power ? "(r/h)" : "q";
  const std::string factor = power == 0   ? ""
                             : power == 1 ? q + " "
                                          : q + "^" + std::to_string(power) + " ";
  return factor + "W" + std::string(derivative, '\'');
}

ProjectionFunction ProjectionFunction::parse(const std::string& text)
{
  static const std::regex grammar(R"(\s*(q(\^([0-9]))?\s*\*?\s*)?W('{0,2})\s*)");
  std::smatch match;
  if (!std::regex_match(text, match, grammar))
    throw InputError("'" + text +
                     "' is not a projection function; allowed: W, W', W'' times an "
                     "optional power of q = |r|/h, e.g. 'q W', 'q^2 W''");
  ProjectionFunction function;
  function.power = match[1].matched ? (match[3].matched ? std::stoi(match[3]) : 1) : 0;
  function.derivative = match[4].length();
  return function;
}

ParticleOperators projection_operators(const ParticleSet& particles,
                                       const Kernel& kernel,
                                       const std::vector<ProjectionFunction>& functions)
{
  std::vector<unsigned int> orders;
  for (unsigned int p = 1; p <= functions.size(); ++p)
    orders.push_back(p);

  return assemble_rows(particles, kernel, [&](const Neighbourhood& nb) {
    Eigen::MatrixXd psi(functions.size(), nb.size());
    for (unsigned int k = 0; k < functions.size(); ++k)
      psi.row(k) = functions[k].values(nb).transpose();
    const Eigen::MatrixXd rows = solve_moment_system(nb, psi, orders, true);
    return OperatorRows{rows.row(0).transpose(), rows.row(1).transpose()};
  });
}

namespace
{
/// The `projection` kind: any Taylor order m = 2 or 3 and any m projection functions.
class Projection : public ParticleMethod
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_particle_parameters(prm);
    declare_entry(prm, "Taylor order", "2", dealii::Patterns::Integer(2, 3),
                  "Order m of the Taylor expansion of A_j - A_i; as many projection functions "
                  "as m are needed.");
    declare_entry(prm, "Projection functions", "W, W'",
                  dealii::Patterns::List(dealii::Patterns::Anything()),
                  "Comma-separated projection functions: W, W' or W'' times an optional power "
                  "of q = |r|/h, e.g. 'W, W', q^2 W''. Interior particles need at least one odd "
                  "function (one with W').");
  }

protected:
  void parse_operator_parameters(dealii::ParameterHandler& prm) override
  {
    functions.clear();
    for (const auto& name : dealii::Utilities::split_string_list(prm.get("Projection functions")))
      try
      {
        functions.push_back(ProjectionFunction::parse(name));
      }
      catch (const InputError& error)
      {
        throw InputError("entry 'Projection functions': " + std::string(error.what()));
      }
    const unsigned int order = prm.get_integer("Taylor order");
    if (functions.size() != order)
      throw InputError("entry 'Projection functions' lists " + std::to_string(functions.size()) +
                       " functions but 'Taylor order' is " + std::to_string(order) +
                       "; give exactly as many functions as the order");
  }
  std::string operator_description() const override
  {
    std::string names;
    for (const auto& function : functions)
      names += (names.empty() ? "" : ", ") + function.name();
    return "projection m = " + std::to_string(functions.size()) + " on {" + names + "}";
  }
  ParticleOperators assemble(const ParticleSet& particles, const Kernel& kernel) const override
  {
    return projection_operators(particles, kernel, functions);
  }

private:
  std::vector<ProjectionFunction> functions;
};
} // namespace

SPHFEM_REGISTER_METHOD_1D(
    Projection,
    "projection",
    "general projection method: Taylor expansion to order m = 2 or 3 projected "
    "on m chosen functions (one m x m solve per particle)")
} // namespace sphfem
