// sphfem-bench: how fast the harness is, measured against what it is built on, in one process.
//
//   sphfem-bench [--quick] [--output FILE]
//
// prints a table and writes benchmarks.csv (or FILE): operator assembly per particle for every
// particle kind with its fitted exponent, the dense spectrum against the bare LAPACK call on the
// same matrix, ARPACK's 20 lowest modes with its exponent, a convergence sweep of every method;
// in 2D and 3D the assembly of K and M against deal.II's MatrixCreator, B-splines' against
// FE_Q's at equal unknowns (1D too), the 20 lowest modes against the bare factorisation and
// ARPACK calls on the same matrices, the highest eigenvalue
// of 1e5 DoFs, and the start-up of a whole sphfem process against the loading of its libraries.
// --quick runs small sizes only (seconds), to check that the program works.

#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/domain.h>
#include <sphfem/core/exact_spectrum.h>
#include <sphfem/core/method.h>
#include <sphfem/core/static_problem.h>
#include <sphfem/equations/elasticity_equation.h>
#include <sphfem/fem/finite_element_model.h>
#include <sphfem/output/csv_table.h>
#include <sphfem/output/run_record.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/solvers/arpack_eigensolver.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/solvers/highest_eigenvalue.h>
#include <sphfem/solvers/matrix_tools.h>
#include <sphfem/solvers/time_integrator.h>
#include <sphfem/sph/particle_method.h>
#include <sphfem/studies/solve_static.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/arpack_solver.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/identity_matrix.h>
#include <deal.II/lac/lapack_templates.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/matrix_creator.h>

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>
#include <Eigen/UmfPackSupport>

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define SPHFEM_HAS_CALLGRIND 1
#else
#define SPHFEM_HAS_CALLGRIND 0
#endif

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <thread>
#include <tuple>

namespace
{
using namespace sphfem;
using blas_int = dealii::types::blas_int;

/// Wall seconds of the fastest of `repeats` runs of `work` (the first run warms caches).
double seconds(const std::function<void()>& work, const unsigned int repeats = 3)
{
  double best = std::numeric_limits<double>::max();
  for (unsigned int k = 0; k < repeats; ++k)
  {
    const auto start = std::chrono::steady_clock::now();
    work();
    best = std::min(
        best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

/// Processor seconds of all the process's threads over wall seconds while `work` runs: 1
/// where one core works, more where BLAS threads work or spin beside it.
double cores_busy(const std::function<void()>& work)
{
  const std::clock_t processor = std::clock();
  const auto start = std::chrono::steady_clock::now();
  work();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return double(std::clock() - processor) / CLOCKS_PER_SEC / wall;
}

/// Least-squares slope of log t against log N: the cost grows like N^slope.
double fitted_exponent(const std::vector<double>& n, const std::vector<double>& t)
{
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < n.size(); ++k)
  {
    const double x = std::log(n[k]), y = std::log(t[k]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double m = n.size();
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

/// One row of benchmarks.csv: what was measured, of which method or case, its size, seconds,
/// seconds per unit (or a second time) and the ratio.
void add_row(CsvTable& table,
             const std::string& benchmark,
             const std::string& method,
             const unsigned int n,
             const double seconds,
             const double per_unit,
             const double ratio)
{
  table.new_row().add(benchmark).add(method).add(n).add(seconds).add(per_unit).add(ratio);
}

/// The bare LAPACK call the harness makes for `problem`, on dense copies made beforehand.
std::function<void()> bare_lapack(const MatrixPair& problem, const std::string& driver)
{
  const blas_int n = problem.size();
  const std::vector<double> a0 = dense_column_major(problem.A);
  const std::vector<double> b0 =
      problem.has_identity_mass() ? std::vector<double>() : dense_column_major(problem.B);
  return [=]() {
    std::vector<double> a = a0, b = b0, w(n), wi(n), work(1);
    blas_int info = 0, lwork = -1;
    const char no = 'N', upper = 'U';
    if (driver == "dgeev")
    {
      double unused = 0;
      const blas_int one = 1;
      dealii::geev(&no, &no, &n, a.data(), &n, w.data(), wi.data(), &unused, &one, &unused, &one,
                   work.data(), &lwork, &info);
      lwork = work[0];
      work.resize(lwork);
      dealii::geev(&no, &no, &n, a.data(), &n, w.data(), wi.data(), &unused, &one, &unused, &one,
                   work.data(), &lwork, &info);
    }
    else
    {
      const blas_int itype = 1;
      dealii::sygv(&itype, &no, &upper, &n, a.data(), &n, b.data(), &n, w.data(), work.data(),
                   &lwork, &info);
      lwork = work[0];
      work.resize(lwork);
      dealii::sygv(&itype, &no, &upper, &n, a.data(), &n, b.data(), &n, w.data(), work.data(),
                   &lwork, &info);
    }
  };
}

std::string machine()
{
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(cpuinfo, line))
    if (line.rfind("model name", 0) == 0)
    {
      model = line.substr(line.find(':') + 2);
      break;
    }
  std::string blas;
  for (const auto& library : RunRecord::linear_algebra_libraries())
    blas += (blas.empty() ? "" : ", ") + library;
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) +
         " hardware threads; " + blas;
}

/// deal.II's own assembly of K and M on the mesh `model` would have: the DoFs, the sparsity
/// pattern and MatrixCreator's two calls, with the same Gauss rule.
template <int dim>
double matrix_creator_seconds(const Domain<dim>& domain, const FiniteElementSettings& settings)
{
  dealii::Triangulation<dim> triangulation;
  domain.make_mesh(triangulation, settings.resolution);
  const dealii::FE_Q<dim> fe(settings.degree);
  return seconds(
      [&] {
        dealii::DoFHandler<dim> dof_handler(triangulation);
        dof_handler.distribute_dofs(fe);
        dealii::DynamicSparsityPattern dsp(dof_handler.n_dofs());
        dealii::DoFTools::make_sparsity_pattern(dof_handler, dsp);
        dealii::SparsityPattern pattern;
        pattern.copy_from(dsp);
        dealii::SparseMatrix<double> stiffness(pattern), mass(pattern);
        const dealii::QGauss<dim> quadrature(settings.degree + 1);
        dealii::MatrixCreator::create_laplace_matrix(dof_handler, quadrature, stiffness);
        dealii::MatrixCreator::create_mass_matrix(dof_handler, quadrature, mass);
      },
      3);
}

/// deal.II's ArpackSolver for the `n` eigenvalues nearest `shift`, with `factors` (an Eigen
/// factorisation of A - shift B) as the shifted inverse, as a user would call it. With
/// `probe`, then the runs that the harness makes to catch missed copies of a repeated
/// eigenvalue, bare too: ArpackSolver on the inverse deflated by the eigenvectors found
/// (B-orthonormalised), one value, with the harness's arpack_probe settings and start, and
/// where that sees a nearer eigenvalue a full deflated run for the missed ones, up to the
/// harness's three rounds.
template <typename Factorisation>
void bare_arpack(const MatrixPair& problem,
                 const Factorisation& factors,
                 const double shift,
                 const unsigned int n,
                 const bool probe)
{
  const unsigned int size = problem.size();
  struct Inverse
  {
    const Factorisation& factors;
    const std::vector<dealii::Vector<double>>& locked;
    const std::vector<dealii::Vector<double>>& locked_times_mass;
    void vmult(dealii::Vector<double>& dst, const dealii::Vector<double>& src) const
    {
      Eigen::Map<Eigen::VectorXd>(dst.begin(), dst.size()) =
          factors.solve(Eigen::Map<const Eigen::VectorXd>(src.begin(), src.size()));
      for (std::size_t k = 0; k < locked.size(); ++k)
        dst.add(-(locked_times_mass[k] * dst), locked[k]);
    }
  };
  const auto run = [&](const unsigned int wanted, const Inverse& inverse,
                       dealii::SolverControl& control, const unsigned int arnoldi_vectors,
                       const bool scrambled_start, std::vector<std::complex<double>>& values) {
    dealii::ArpackSolver solver(
        control, dealii::ArpackSolver::AdditionalData(
                     arnoldi_vectors, dealii::ArpackSolver::largest_magnitude, problem.symmetric));
    solver.set_shift(shift);
    values.assign(wanted, 0.0);
    std::vector<dealii::Vector<double>> vectors(wanted + 1, dealii::Vector<double>(size));
    dealii::Vector<double> start(size);
    for (unsigned int i = 0; i < size; ++i)
      start[i] = arpack_start_component(i, scrambled_start);
    solver.set_initial_vector(start);
    if (problem.has_identity_mass())
      solver.solve(problem.A, dealii::IdentityMatrix(size), inverse, values, vectors, wanted);
    else
      solver.solve(problem.A, problem.B, inverse, values, vectors, wanted);
    vectors.resize(wanted);
    return vectors;
  };
  const std::vector<dealii::Vector<double>> none;
  const auto full_vectors = [](const unsigned int wanted) {
    return std::max(2 * wanted + 2, wanted + 40);
  };
  dealii::SolverControl control(1000, 1e-12);
  std::vector<std::complex<double>> values;
  std::vector<dealii::Vector<double>> found =
      run(n, Inverse{factors, none, none}, control, full_vectors(n), false, values);
  if (!probe)
    return;
  // The harness's rounds: a probe of the operator deflated by what was found; where it sees an
  // eigenvalue nearer the shift than the farthest found, a full deflated run for the missed
  // copies, then the next round.
  const auto distance = [shift](const std::complex<double> lambda) {
    return std::abs(lambda - shift);
  };
  std::vector<dealii::Vector<double>> locked, locked_times_mass;
  const auto lock = [&](std::vector<dealii::Vector<double>>& vectors) {
    for (auto& v : vectors)
    {
      for (std::size_t k = 0; k < locked.size(); ++k)
        v.add(-(locked_times_mass[k] * v), locked[k]);
      dealii::Vector<double> bv(size);
      if (problem.has_identity_mass())
        bv = v;
      else
        problem.B.vmult(bv, v);
      const double norm = std::sqrt(v * bv);
      v /= norm;
      bv /= norm;
      locked.push_back(v);
      locked_times_mass.push_back(bv);
    }
  };
  lock(found);
  double farthest = 0.0;
  for (const auto& lambda : values)
    farthest = std::max(farthest, distance(lambda));
  const unsigned int extra = std::min(std::max(4u, n / 4), size - 3 - n);
  for (unsigned int round = 0; round < 3; ++round)
  {
    if (extra == 0 || locked.size() + extra + 18 >= size)
      return;
    dealii::SolverControl probe_control(arpack_probe.restarts, arpack_probe.tolerance);
    std::vector<std::complex<double>> probe_values;
    try
    {
      run(1, Inverse{factors, locked, locked_times_mass}, probe_control, arpack_probe.vectors, true,
          probe_values);
    }
    catch (const dealii::ExceptionBase&)
    {
      // Not converged in its restarts: the harness then takes the full deflated run's word.
      probe_values.clear();
    }
    if (!probe_values.empty() && !(distance(probe_values.front()) < farthest * (1 - 1e-9)))
      return;
    dealii::SolverControl more_control(1000, 1e-12);
    std::vector<std::complex<double>> more_values;
    std::vector<dealii::Vector<double>> more =
        run(extra, Inverse{factors, locked, locked_times_mass}, more_control, full_vectors(extra),
            true, more_values);
    std::vector<dealii::Vector<double>> missed;
    for (std::size_t k = 0; k < more.size(); ++k)
      if (distance(more_values[k]) < farthest * (1 - 1e-12))
        missed.push_back(std::move(more[k]));
    if (missed.empty())
      return;
    lock(missed);
  }
}

/// The bare calls behind the 20 lowest modes: the factorisation of A - shift B (a symmetric
/// pair by CHOLMOD's Cholesky of its lower half; otherwise, B the identity, by UMFPACK's LU
/// through Eigen with the harness's ordering and without iterative refinement) and deal.II's
/// ArpackSolver, with the harness's shift, Arnoldi vectors and tolerance, nothing else; with
/// `probe`, the runs for missed copies as well (see bare_arpack).
double bare_arpack_seconds(const MatrixPair& problem,
                           const double shift,
                           const unsigned int n,
                           const bool probe = false)
{
  return seconds(
      [&] {
        using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
        const unsigned int size = problem.size();
        const bool lower_half = problem.symmetric;
        std::vector<Eigen::Triplet<double, int>> entries;
        for (unsigned int i = 0; i < size; ++i)
        {
          for (auto entry = problem.A.begin(i); entry != problem.A.end(i); ++entry)
            if (!lower_half || entry->column() <= i)
              entries.emplace_back(i, entry->column(), entry->value());
          if (problem.has_identity_mass())
            entries.emplace_back(i, i, -shift);
          else
            for (auto entry = problem.B.begin(i); entry != problem.B.end(i); ++entry)
              if (!lower_half || entry->column() <= i)
                entries.emplace_back(i, entry->column(), -shift * entry->value());
        }
        Matrix shifted(size, size);
        shifted.setFromTriplets(entries.begin(), entries.end());
        if (problem.symmetric)
        {
          const Eigen::CholmodSupernodalLLT<Matrix, Eigen::Lower> cholesky(shifted);
          bare_arpack(problem, cholesky, shift, n, probe);
          return;
        }
        Eigen::UmfPackLU<Matrix> lu;
        lu.umfpackControl()(UMFPACK_ORDERING) = UMFPACK_ORDERING_METIS;
        lu.umfpackControl()(UMFPACK_IRSTEP) = 0;
        lu.compute(shifted);
        bare_arpack(problem, lu, shift, n, probe);
      },
      1);
}

/// Wall seconds of this program run again with `arguments` (a whole process, start-up
/// included), the fastest of `repeats`.
double process_seconds(const std::string& program,
                       const std::vector<std::string>& arguments,
                       const unsigned int repeats = 5)
{
  return seconds(
      [&] {
        // What this process has buffered must not be written again by the child.
        std::cout.flush();
        std::fflush(nullptr);
        const pid_t pid = fork();
        if (pid == 0)
        {
          std::vector<char*> argv = {const_cast<char*>(program.c_str())};
          for (const auto& argument : arguments)
            argv.push_back(const_cast<char*>(argument.c_str()));
          argv.push_back(nullptr);
          const int null = open("/dev/null", O_WRONLY);
          if (null < 0 || dup2(null, 1) < 0 || dup2(null, 2) < 0)
            _exit(97);
          execv(program.c_str(), argv.data());
          _exit(98);
        }
        int status = 0;
        waitpid(pid, &status, 0);
      },
      repeats);
}

/// The operator assembly of every particle kind on `domain` at each resolution (intervals
/// along the first edge): seconds per particle, particles per second, the fitted exponent.
template <int dim>
void assembly_rates(CsvTable& table,
                    const std::string& benchmark,
                    const Domain<dim>& domain,
                    const std::vector<unsigned int>& resolutions)
{
  for (const auto& [name, kind] : MethodRegistry<dim>::entries())
  {
    const auto method = create_method<dim>(name);
    // Element kinds have no particle operators: their assembly is measured below.
    const auto* particle_kind = dynamic_cast<const ParticleMethod<dim>*>(method.get());
    if (particle_kind == nullptr)
      continue;
    const auto& particles_method = *particle_kind;
    std::vector<double> sizes, times;
    std::cout << "  " << std::setw(16) << std::left << name << std::right;
    for (const unsigned int n : resolutions)
    {
      const ParticleSet<dim> particles = particles_method.particles(domain, n);
      const double size = particles.size();
      // Best of two at least: the first touch of fresh memory at 1e6 particles costs as much
      // again.
      const double t =
          seconds([&] { particles_method.operators(particles, domain); }, size >= 1e5 ? 2 : 3);
      sizes.push_back(size);
      times.push_back(t);
      add_row(table, benchmark, name, static_cast<unsigned int>(size), t, t / size, std::nan(""));
      std::cout << "  N=" << size << ": " << 1e6 * t / size << " us (" << size / t << "/s)";
    }
    const double exponent = fitted_exponent(sizes, times);
    add_row(table, benchmark + " exponent", name, 0u, std::nan(""), std::nan(""), exponent);
    std::cout << "  exponent " << exponent << "\n";
  }
}

/// What every benchmark writes to and how large it runs.
struct Bench
{
  CsvTable& table;
  bool quick;
  /// This program's path, for the start-up benchmark.
  std::string program;
};

/// Operator assembly per particle, every particle kind, on the bar and on the square's
/// lattice; the cost should grow like N (the target for the corrected kinds in 2D:
/// 5e5 particles per second per core, exponent at most 1.05).
void particle_assembly(Bench& bench)
{
  CsvTable& table = bench.table;
  const bool quick = bench.quick;
  const Domain<1> bar;
  std::cout << "\noperator assembly (gradient and Laplacian), per particle:\n";
  assembly_rates<1>(table, "assembly", bar,
                    quick ? std::vector<unsigned int>{999, 9999}
                          : std::vector<unsigned int>{999, 9999, 99999, 999999});
  std::cout << "\noperator assembly in 2D, the unit square's lattice:\n";
  const Domain<2> square;
  assembly_rates<2>(table, "assembly 2d", square,
                    quick ? std::vector<unsigned int>{31, 99}
                          : std::vector<unsigned int>{31, 99, 316, 499});
}

/// The unit box on rollers with linear elasticity (E = 1, nu = 0.3, rho = 1).
template <int dim>
Domain<dim> elastic_roller_box()
{
  Domain<dim> domain;
  domain.conditions.assign(2 * dim, BoundaryCondition::roller);
  domain.equation = make_elasticity<dim>(1.0, 0.3);
  return domain;
}

/// The elastic forms whose assembly is counted: label, kind, 'Elastic form', 'Boundary
/// treatment'. Cut at the rollers, the direct form eliminates the tangential components of the
/// faces' particles through their traction rows, whose inverse couples all of them.
const std::vector<std::tuple<std::string, std::string, std::string, std::string>>
    elastic_assembly_cases = {
        {"elastic sph-classical nested", "sph-classical", "nested", "truncated"},
        {"elastic mfpm direct", "mfpm", "direct", "mirror"},
        {"elastic mfpm-corrected direct", "mfpm-corrected", "direct", "mirror"},
        {"elastic mfpm-corrected direct cut", "mfpm-corrected", "direct", "truncated"}};

/// Instructions per particle of the 2D operator assembly (gradient and Laplacian), counted by
/// callgrind, since wall time on these machines varies by 3x between days and instruction
/// counts do not: the unit square's 101 x 101 lattice (N = 10201), h = 2 dx, each kind's second
/// assembly (the first fills what is built once); and the whole elastic eigenproblem of the
/// same lattice on the roller square for the nested form on the classical gradient and the
/// direct forms, against the scalar rows the issue sets them beside. This program runs
/// itself again under `valgrind --tool=callgrind`, which counts only the assemblies and dumps
/// each one's count.
void assembly_instructions(Bench& bench)
{
#if !SPHFEM_HAS_CALLGRIND
  (void)bench;
  std::cout << "\ninstructions per particle of the 2D assembly: built without valgrind's "
               "headers (Debian's valgrind): not measured\n";
#else
  const Domain<2> square;
  // --quick counts a 31 x 31 lattice, to check that the count works in seconds.
  const unsigned int intervals = bench.quick ? 30 : 100;
  const unsigned int n_particles = (intervals + 1) * (intervals + 1);
  if (RUNNING_ON_VALGRIND)
  {
    for (const auto& [name, kind] : MethodRegistry<2>::entries())
    {
      const auto method = create_method<2>(name);
      const auto* particle_kind = dynamic_cast<const ParticleMethod<2>*>(method.get());
      if (particle_kind == nullptr)
        continue;
      const ParticleSet<2> particles = particle_kind->particles(square, intervals);
      particle_kind->operators(particles, square);
      CALLGRIND_TOGGLE_COLLECT;
      particle_kind->operators(particles, square);
      CALLGRIND_TOGGLE_COLLECT;
      CALLGRIND_DUMP_STATS_AT(name.c_str());
    }
    const Domain<2> roller_square = elastic_roller_box<2>();
    for (const auto& [label, kind, form, treatment] : elastic_assembly_cases)
    {
      const auto method =
          create_method<2>(kind, {{"Elastic form", form}, {"Boundary treatment", treatment}});
      method->check(roller_square);
      method->eigenproblem(roller_square, intervals);
      CALLGRIND_TOGGLE_COLLECT;
      method->eigenproblem(roller_square, intervals);
      CALLGRIND_TOGGLE_COLLECT;
      CALLGRIND_DUMP_STATS_AT(label.c_str());
    }
    return;
  }
  std::cout << "\ninstructions per particle of the 2D assembly (callgrind, N = " << n_particles
            << ", h = 2 dx):\n";
  if (std::system("command -v valgrind > /dev/null 2>&1") != 0)
  {
    std::cout << "  valgrind is not installed: not measured\n";
    return;
  }
  const std::filesystem::path directory = std::filesystem::temp_directory_path() /
                                          ("sphfem-bench-callgrind-" + std::to_string(getpid()));
  std::filesystem::create_directories(directory);
  const std::string command =
      "valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file='" +
      (directory / "out").string() + "' '" + bench.program + "' --only assembly-instructions" +
      (bench.quick ? " --quick" : "") + " --output '" + (directory / "child.csv").string() +
      "' > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  // Each dump: "desc: Trigger: Client Request: <kind>" and "totals: <instructions>".
  std::map<std::string, double> per_particle;
  for (const auto& entry : std::filesystem::directory_iterator(directory))
  {
    std::ifstream in(entry.path());
    std::string line, kind;
    double total = -1;
    while (std::getline(in, line))
      if (line.rfind("desc: Trigger: Client Request: ", 0) == 0)
        kind = line.substr(std::string("desc: Trigger: Client Request: ").size());
      else if (line.rfind("totals: ", 0) == 0)
        total = std::stod(line.substr(8));
    if (!kind.empty() && total >= 0)
      per_particle[kind] = total / std::pow(intervals + 1.0, 2);
  }
  std::filesystem::remove_all(directory);
  if (status != 0 || per_particle.empty())
  {
    std::cout << "  the run under valgrind failed (status " << status << ")\n";
    return;
  }
  // The targets, in instructions per particle.
  const std::map<std::string, double> targets = {
      {"sph-brookshaw", 8000}, {"mfpm", 20000}, {"mfpm-corrected", 30000}};
  for (const auto& [kind, instructions] : per_particle)
  {
    if (kind.rfind("elastic ", 0) == 0)
      continue;
    const auto target = targets.find(kind);
    add_row(bench.table, "assembly 2d instructions", kind, n_particles, std::nan(""), instructions,
            target == targets.end() ? std::nan("") : instructions / target->second);
    std::cout << "  " << std::setw(16) << std::left << kind << std::right << " "
              << std::setprecision(4) << instructions / 1000 << "k"
              << (target == targets.end()
                      ? std::string()
                      : " (target " + std::to_string(int(target->second / 1000)) + "k)")
              << "\n";
  }
  std::cout << "the whole elastic eigenproblem on the roller square against a scalar kind's "
               "operators:\n";
  for (const auto& [label, kind, form, treatment] : elastic_assembly_cases)
  {
    const std::string baseline = form == "nested" ? "sph-brookshaw" : "mfpm-corrected";
    const double target = form == "nested" ? 4.0 : 2.0;
    if (!per_particle.count(label) || !per_particle.count(baseline))
      continue;
    const double ratio = per_particle.at(label) / per_particle.at(baseline);
    add_row(bench.table, "elastic assembly 2d instructions", label, n_particles,
            per_particle.at(label), per_particle.at(baseline), ratio);
    std::cout << "  " << std::setw(30) << std::left << label << std::right << " "
              << std::setprecision(4) << per_particle.at(label) / 1000 << "k, " << ratio << " x "
              << baseline << " (target " << target << ")\n";
  }
#endif
}

/// The whole dense harness against the bare LAPACK call on the same matrix.
void dense_spectrum(Bench& bench)
{
  CsvTable& table = bench.table;
  const bool quick = bench.quick;
  const Domain<1> bar;
  const std::vector<unsigned int> dense_sizes =
      quick ? std::vector<unsigned int>{200, 400}
            : std::vector<unsigned int>{500, 1000, 2000, 4000};
  std::cout << "\ndense spectrum, harness (assembly excluded) / bare LAPACK call:\n";
  const std::vector<std::tuple<std::string, std::unique_ptr<Method<1>>, std::string>> dense_cases =
      [] {
        std::vector<std::tuple<std::string, std::unique_ptr<Method<1>>, std::string>> cases;
        cases.emplace_back("fem-p1", create_method<1>("fem"), "dsygv");
        cases.emplace_back("mfpm-corrected", create_method<1>("mfpm-corrected"), "dgeev");
        return cases;
      }();
  for (const auto& [label, method, driver] : dense_cases)
    for (const unsigned int n : dense_sizes)
    {
      // n + 1 intervals between fixed ends: n unknowns.
      const DiscreteProblem<1> problem = method->eigenproblem(bar, n + 1);
      const unsigned int repeats = n >= 2000 ? 1 : 3;
      const double harness = seconds([&] { compute_all_eigenvalues(problem); }, repeats);
      const double bare = seconds(bare_lapack(problem, driver), repeats);
      add_row(table, "dense spectrum", label, problem.size(), harness, bare, harness / bare);
      std::cout << "  " << std::setw(16) << std::left << label << std::right
                << " N=" << problem.size() << ": " << harness << " s, " << driver << " " << bare
                << " s, ratio " << harness / bare << "\n";
    }
}

/// ARPACK: the 20 lowest modes.
void arpack_bar(Bench& bench)
{
  CsvTable& table = bench.table;
  const bool quick = bench.quick;
  const Domain<1> bar;
  const std::vector<double> arpack_sizes =
      quick ? std::vector<double>{1e4} : std::vector<double>{1e4, 1e5, 1e6};
  std::cout << "\nARPACK, 20 lowest modes (assembly excluded):\n";
  for (const std::string kind : {"fem", "mfpm-corrected"})
  {
    const auto method = create_method<1>(kind);
    std::vector<double> times;
    for (const double n : arpack_sizes)
    {
      const DiscreteProblem<1> problem = method->eigenproblem(bar, n);
      const double t = seconds(
          [&] {
            arpack_eigenpairs(problem, 20, -0.5 * std::pow(bar.exact_spectrum().wavenumber(1), 2));
          },
          1);
      times.push_back(t);
      add_row(table, "arpack lowest 20", kind, problem.size(), t, t / n, std::nan(""));
      std::cout << "  " << std::setw(16) << std::left << kind << std::right
                << " N=" << problem.size() << ": " << t << " s\n";
    }
    if (times.size() > 1)
    {
      const double exponent = fitted_exponent(arpack_sizes, times);
      add_row(table, "arpack exponent", kind, 0u, std::nan(""), std::nan(""), exponent);
      std::cout << "  " << kind << " exponent " << exponent << "\n";
    }
  }
}

/// ARPACK on the square: the 20 lowest modes of MFPM and CSPM (real spectra) on a lattice
/// of up to 2.5e5 particles, against a target of 60 s.
void arpack_particles_2d(Bench& bench)
{
  CsvTable& table = bench.table;
  const bool quick = bench.quick;
  const Domain<2> square;
  std::cout << "\nARPACK in 2D, 20 lowest modes of the fixed square (assembly excluded):\n";
  for (const std::string kind : {"mfpm", "cspm"})
  {
    const auto method = create_method<2>(kind);
    for (const unsigned int edge :
         quick ? std::vector<unsigned int>{101} : std::vector<unsigned int>{101, 317, 501})
    {
      const DiscreteProblem<2> problem = method->eigenproblem(square, edge - 1);
      const double k1 = square.exact_spectrum().wavenumber(1), shift = -0.5 * k1 * k1;
      // Interleaved, the best of two: a run of 10 s varies by up to 20% from the next here.
      double t = std::numeric_limits<double>::max(), bare = t;
      for (unsigned int round = 0; round < 2; ++round)
      {
        bare = std::min(bare, bare_arpack_seconds(problem, shift, 20));
        t = std::min(t, seconds([&] { arpack_eigenpairs(problem, 20, shift); }, 1));
      }
      add_row(table, "arpack 2d lowest 20", kind, problem.size(), t, bare, t / bare);
      std::cout << "  " << std::setw(16) << std::left << kind << std::right
                << " N=" << problem.size() << ": " << t << " s, bare UMFPACK + ArpackSolver "
                << bare << " s, ratio " << t / bare << "\n";
    }
  }
}

/// A convergence sweep of every method: both static cases, 16 to 65536 intervals.
void convergence_sweep(Bench& bench)
{
  CsvTable& table = bench.table;
  const bool quick = bench.quick;
  const Domain<1> bar;
  std::cout << "\nconvergence sweep, dirichlet-dirichlet and dirichlet-neumann, 16 .. "
            << (quick ? 256 : 65536) << " intervals:\n";
  const StaticProblem<1> seed;
  for (const auto& [name, kind] : MethodRegistry<1>::entries())
  {
    const auto method = create_method<1>(name);
    const double t = seconds(
        [&] {
          for (const char* name : {"dirichlet-dirichlet", "dirichlet-neumann"})
            for (unsigned int n = 16; n <= (quick ? 256u : 65536u); n *= 2)
              solve_static(*method, bar, seed.with_case(name, bar), n);
        },
        1);
    add_row(table, "convergence sweep", name, quick ? 256u : 65536u, t, std::nan(""), std::nan(""));
    std::cout << "  " << std::setw(16) << std::left << name << std::right << " " << t << " s\n";
  }
}

/// Assembly of K and M in 2D and 3D: sphfem's (one pass, fixed DoFs eliminated, with the
/// element bound and the coordinates) against deal.II's MatrixCreator on the same mesh.
void fe_assembly(Bench& bench)
{
  CsvTable& table = bench.table;
  const bool quick = bench.quick;
  std::cout << "\nassembly of K and M, sphfem / deal.II MatrixCreator (same mesh and rule):\n";
  const auto assembly_case = [&](const std::string& label, auto domain, const unsigned int p,
                                 const unsigned int cells) {
    FiniteElementSettings settings;
    settings.degree = p;
    settings.resolution = cells;
    using Model = FiniteElementModel<decltype(domain)::dimension>;
    const Model model(domain, settings);
    // The best of three each: the first call of a process pays for touching fresh memory.
    const double ours = seconds([&] { model.eigenproblem(); }, 3);
    const double reference = matrix_creator_seconds(domain, settings);
    // MatrixCreator runs on every thread deal.II may use, sphfem's assembly on one: both
    // references, so that neither hides the other.
    const unsigned int threads = dealii::MultithreadInfo::n_threads();
    dealii::MultithreadInfo::set_thread_limit(1);
    const double one_thread = matrix_creator_seconds(domain, settings);
    dealii::MultithreadInfo::set_thread_limit(threads);
    const auto n = static_cast<unsigned int>(model.n_dofs());
    add_row(table, "assembly K and M", label, n, ours, reference, ours / reference);
    add_row(table, "assembly K and M against one thread", label, n, ours, one_thread,
            ours / one_thread);
    std::cout << "  " << std::setw(16) << std::left << label << std::right << " DoFs=" << n << ": "
              << ours << " s, MatrixCreator " << reference << " s on " << threads
              << " threads (ratio " << ours / reference << "), " << one_thread
              << " s on one (ratio " << ours / one_thread << ")\n";
  };
  assembly_case("2D FE_Q(1)", Domain<2>(), 1, quick ? 100 : 1000);
  assembly_case("3D FE_Q(2)", Domain<3>(), 2, quick ? 8 : 29);
}

/// The same for B-splines against FE_Q of the same degree at about equal unknowns: the
/// bspline kind's eigenproblem (assembly, end conditions, coordinates) against the fem kind's.
void spline_assembly(Bench& bench)
{
  CsvTable& table = bench.table;
  const bool quick = bench.quick;
  const Domain<1> bar;
  std::cout << "\nassembly of K and M, B-splines / FE_Q(p) at about equal unknowns:\n";
  const auto spline_case = [&](const std::string& label, auto domain, const unsigned int p,
                               const unsigned int spline_elements, const unsigned int fe_cells) {
    constexpr int dim = decltype(domain)::dimension;
    const auto spline = create_method<dim>("bspline", {{"Degree", std::to_string(p)}});
    const auto fe = create_method<dim>("fem", {{"Degree", std::to_string(p)}});
    const unsigned int unknowns = spline->eigenproblem(domain, spline_elements).size();
    const double ours = seconds([&] { spline->eigenproblem(domain, spline_elements); }, 3);
    const double reference = seconds([&] { fe->eigenproblem(domain, fe_cells); }, 3);
    add_row(table, "assembly splines", label, unknowns, ours, reference, ours / reference);
    std::cout << "  " << std::setw(16) << std::left << label << std::right
              << " unknowns=" << unknowns << ": " << ours << " s, FE_Q(" << p << ") " << reference
              << " s, ratio " << ours / reference << "\n";
  };
  spline_case("1D p = 3", bar, 3, quick ? 3000 : 300000, quick ? 1000 : 100000);
  spline_case("2D p = 2", Domain<2>(), 2, quick ? 100 : 500, quick ? 50 : 250);
  spline_case("3D p = 2", Domain<3>(), 2, quick ? 10 : 40, quick ? 5 : 20);
}

/// The 20 lowest modes in 2D and 3D: the harness (arpack_eigenpairs: factorisation,
/// ARPACK, the backward-error checks, the probe for missed copies of repeated eigenvalues)
/// against the same factorisation and ARPACK calls made bare, and against the first ARPACK
/// run alone, which is what the probe costs on top; the harness without its probe too.
void lowest_modes(Bench& bench)
{
  CsvTable& table = bench.table;
  const bool quick = bench.quick;
  std::cout << "\n20 lowest modes, harness / bare CHOLMOD + ArpackSolver (assembly excluded):\n";
  const auto lowest_case = [&](const std::string& label, auto domain, const unsigned int p,
                               const std::vector<unsigned int>& sizes) {
    std::vector<double> dofs, times;
    for (const unsigned int cells : sizes)
    {
      FiniteElementSettings settings;
      settings.degree = p;
      settings.resolution = cells;
      using Model = FiniteElementModel<decltype(domain)::dimension>;
      const auto problem = Model(domain, settings).eigenproblem();
      const double k1 = domain.exact_spectrum().wavenumber(1), shift = -0.5 * k1 * k1;
      ArpackOptions without_probe;
      without_probe.resolve_multiplicities = false;
      // Interleaved, and the best of two where a run takes seconds, so that none of them pays
      // alone for the first touch of its memory or a slow moment of the machine.
      double bare = std::numeric_limits<double>::max(), bare_with_probe = bare, layer = bare,
             harness = bare;
      // The cores each keeps busy (its last round): the harness runs its solves on one BLAS
      // thread, the bare calls on as many as OpenBLAS starts.
      double harness_cores = 0.0, bare_cores = 0.0;
      for (unsigned int round = 0; round < 2 && (round == 0 || bare < 10); ++round)
      {
        bare_cores =
            cores_busy([&] { bare = std::min(bare, bare_arpack_seconds(problem, shift, 20)); });
        bare_with_probe = std::min(bare_with_probe, bare_arpack_seconds(problem, shift, 20, true));
        layer = std::min(layer,
                         seconds([&] { arpack_eigenpairs(problem, 20, shift, without_probe); }, 1));
        harness_cores = cores_busy([&] {
          harness = std::min(harness, seconds([&] { arpack_eigenpairs(problem, 20, shift); }, 1));
        });
      }
      dofs.push_back(problem.size());
      times.push_back(harness);
      add_row(table, "arpack lowest 20", label, problem.size(), harness, bare_with_probe,
              harness / bare_with_probe);
      add_row(table, "arpack lowest 20 against one bare run", label, problem.size(), harness, bare,
              harness / bare);
      add_row(table, "arpack lowest 20 without probe", label, problem.size(), layer, bare,
              layer / bare);
      add_row(table, "arpack lowest 20 cores busy harness over bare", label, problem.size(),
              harness_cores, bare_cores, harness_cores / bare_cores);
      // dt_crit beside the modes, as the spectrum study's default finds it (target: 0.1).
      HighestEigenvalue highest;
      const double highest_time = seconds(
          [&] { highest = highest_eigenvalue(problem, HighestEigenvalueMethod::automatic); }, 1);
      add_row(table, "highest mode (auto) / arpack lowest 20", label, problem.size(), highest_time,
              harness, highest_time / harness);
      std::cout << "  " << std::setw(16) << std::left << label << std::right
                << " DoFs=" << problem.size() << ": harness " << harness
                << " s; bare run and bare probe " << bare_with_probe << " s, ratio "
                << harness / bare_with_probe << "; against the bare run alone (" << bare << " s) "
                << harness / bare << "; the harness without its probe " << layer << " s, ratio "
                << layer / bare << "; the highest mode (auto: "
                << (highest.is_upper_bound ? "the bound" : "the iteration") << ") " << highest_time
                << " s, ratio " << highest_time / harness << " (target 0.1); cores busy: harness "
                << harness_cores << ", bare calls " << bare_cores << "\n";
    }
    if (dofs.size() > 1)
    {
      const double exponent = fitted_exponent(dofs, times);
      add_row(table, "arpack exponent", label, 0u, std::nan(""), std::nan(""), exponent);
      std::cout << "  " << label << " exponent " << exponent << "\n";
    }
  };
  lowest_case("2D FE_Q(1)", Domain<2>(), 1,
              quick ? std::vector<unsigned int>{100} : std::vector<unsigned int>{250, 500, 1000});
  lowest_case("3D FE_Q(2)", Domain<3>(), 2,
              quick ? std::vector<unsigned int>{8} : std::vector<unsigned int>{12, 20, 29});
}

/// The highest eigenvalue (dt_crit) of 1e5 DoFs: the time, and whether it was pinned down.
void highest_eigenvalue_case(Bench& bench)
{
  CsvTable& table = bench.table;
  const bool quick = bench.quick;
  const Domain<1> bar;
  std::cout << "\nhighest eigenvalue of 1e5 DoFs (assembly excluded):\n";
  const auto highest_case = [&](const std::string& label, const auto& problem) {
    HighestEigenvalue highest, automatic;
    const double t = seconds([&] { highest = highest_eigenvalue(problem); }, 1);
    const double relative = highest.error_bound / std::abs(highest.value);
    add_row(table, "highest eigenvalue", label, problem.size(), t, relative,
            highest.converged ? 1.0 : 0.0);
    const double t_automatic = seconds(
        [&] { automatic = highest_eigenvalue(problem, HighestEigenvalueMethod::automatic); }, 1);
    const double automatic_relative = automatic.error_bound / std::abs(automatic.value);
    add_row(table, "highest eigenvalue (auto) / iteration", label, problem.size(), t_automatic,
            automatic_relative, t_automatic / t);
    std::cout << "  " << std::setw(24) << std::left << label << std::right << " iteration " << t
              << " s, relative error bound " << relative
              << (highest.converged ? "" : " (not pinned down to 1e-7: reported with its bound)")
              << "; auto " << t_automatic << " s (ratio " << t_automatic / t << "), "
              << (automatic.is_upper_bound ? "the upper bound" : "iterated") << ", relative margin "
              << automatic_relative << "\n";
  };
  const unsigned int target = quick ? 10000 : 100000;
  for (unsigned int p = 1; p <= 4; ++p)
    for (const MassMatrix mass : {MassMatrix::consistent, MassMatrix::lumped})
    {
      FiniteElementSettings settings;
      settings.degree = p;
      settings.mass_matrix = mass;
      settings.resolution = target / p;
      highest_case("1D FE_Q(" + std::to_string(p) + ") " + mass_matrix_names().name(mass),
                   FiniteElementModel<1>(bar, settings).eigenproblem());
    }
  for (unsigned int p = 1; p <= 2; ++p)
    for (const MassMatrix mass : {MassMatrix::consistent, MassMatrix::lumped})
    {
      FiniteElementSettings settings;
      settings.degree = p;
      settings.mass_matrix = mass;
      settings.resolution = static_cast<unsigned int>(std::sqrt(double(target))) / p;
      highest_case("2D FE_Q(" + std::to_string(p) + ") " + mass_matrix_names().name(mass),
                   FiniteElementModel<2>(Domain<2>(), settings).eigenproblem());
    }
  for (const MassMatrix mass : {MassMatrix::consistent, MassMatrix::lumped})
  {
    FiniteElementSettings settings;
    settings.degree = 2;
    settings.mass_matrix = mass;
    settings.resolution = static_cast<unsigned int>(std::cbrt(double(target))) / 2;
    highest_case("3D FE_Q(2) " + mass_matrix_names().name(mass),
                 FiniteElementModel<3>(Domain<3>(), settings).eigenproblem());
  }
}

/// Explicit time integration: the whole central-difference step against the bare product
/// with A on the same matrix, in this process (target: at most 1.3). dt from Gershgorin's
/// bound, inside the stable range.
void central_difference(Bench& bench)
{
  CsvTable& table = bench.table;
  const bool quick = bench.quick;
  const Domain<1> bar;
  std::cout << "\ncentral differences, one step / the bare product with A:\n";
  const auto transient_case = [&](const std::string& label, const auto& problem,
                                  const unsigned int steps) {
    const unsigned int n = problem.size();
    dealii::Vector<double> u0(n), product(n);
    for (unsigned int i = 0; i < n; ++i)
      u0[i] = std::sin(0.1 * i);
    TimeIntegrator integrator(problem, TimeScheme::central_difference,
                              1.0 / std::sqrt(eigenvalue_upper_bound(problem)));
    integrator.start(u0, dealii::Vector<double>(n));
    const double whole = seconds(
        [&] {
          for (unsigned int k = 0; k < steps; ++k)
            integrator.step();
        },
        1);
    const double bare = seconds(
        [&] {
          for (unsigned int k = 0; k < steps; ++k)
            problem.A.vmult(product, u0);
        },
        1);
    add_row(table, "central difference steps", label, n, whole, whole / steps, whole / bare);
    std::cout << "  " << std::setw(32) << std::left << label << std::right << " N=" << n << ", "
              << steps << " steps: " << whole << " s (" << steps / whole
              << " steps/s), bare products " << bare << " s, ratio " << whole / bare << "\n";
  };
  transient_case("1D mfpm-corrected bar",
                 create_method<1>("mfpm-corrected")->eigenproblem(bar, quick ? 10000 : 100000),
                 quick ? 1000 : 10000);
  {
    FiniteElementSettings settings;
    settings.mass_matrix = MassMatrix::lumped;
    settings.resolution = quick ? 100 : 316;
    transient_case("2D FE_Q(1) lumped membrane",
                   FiniteElementModel<2>(Domain<2>(), settings).eigenproblem(), quick ? 100 : 1000);
  }
}

/// Start-up: whole sphfem processes against this program loading the same libraries and
/// exiting at once.
void start_up(Bench& bench)
{
  CsvTable& table = bench.table;
  {
    const std::string& self = bench.program;
    const std::string sphfem = self.substr(0, self.rfind('/') + 1) + "sphfem";
    char directory[] = "/tmp/sphfem-bench-XXXXXX";
    if (mkdtemp(directory) != nullptr)
    {
      // A fixed bar of ten elements, every output file and plot, into its own directory.
      const auto tiny_file = [&](const std::string& name) {
        const std::string path = std::string(directory) + "/" + name + ".prm";
        std::ofstream(path) << "set Output directory = " << directory << "/output-" << name
                            << "\nset Overwrite = true\nset Methods = fem\n"
                            << "subsection Method fem\n  set Kind = fem\n"
                            << "  set Number of elements = 10\nend\n";
        return path;
      };
      const double floor = process_seconds(self, {"--exit"});
      std::cout << "\nstart-up, whole processes / loading the libraries (" << floor << " s):\n";
      const auto report = [&](const std::string& label, const double t) {
        add_row(table, "start-up", label, 0u, t, floor, t / floor);
        std::cout << "  " << std::setw(16) << std::left << label << std::right << " " << t
                  << " s, ratio " << t / floor << "\n";
      };
      report("sphfem --version", process_seconds(sphfem, {"--version"}));
      const double one = process_seconds(sphfem, {"-q", tiny_file("tiny")});
      report("a tiny run", one);
      // Ten such files in one process, each with its own output, against one of them.
      std::vector<std::string> batch{"-q"};
      for (unsigned int k = 0; k < 10; ++k)
        batch.push_back(tiny_file("tiny-" + std::to_string(k)));
      const double ten = process_seconds(sphfem, batch);
      add_row(table, "batch", "ten tiny files / one", 10u, ten, one, ten / one);
      std::cout << "  " << std::setw(16) << std::left << "ten tiny files" << std::right << " "
                << ten << " s in one process, one of them " << one << " s, ratio " << ten / one
                << " (target at most 1.5)\n";

      // A sweep of 2D particle spectra (21 x 21, dense), the configurations side by side on
      // the cores against one after another (DEAL_II_NUM_THREADS=1): the computation alone (no
      // gnuplot on the PATH) and with every plot.
      const std::string sweep = std::string(directory) + "/sweep.prm";
      std::ofstream(sweep) << "set Dimension = 2\nset Output directory = " << directory
                           << "/output-sweep\nset Overwrite = true\nset Methods = a, b, c\n"
                           << "subsection Domain\n  set Boundary = fixed\nend\n";
      const bool quick = bench.quick;
      const std::string values =
          quick ? "Smoothing length ratio: 2, 3; Kernel: cubic-spline, wendland-c2"
                : "Smoothing length ratio: 1.7, 2, 2.5, 3, 3.5; Kernel: cubic-spline, "
                  "quintic-spline, wendland-c2, wendland-c4, wendland-c6; Boundary treatment: "
                  "truncated, mirror";
      for (const auto& [label, kind] : std::vector<std::pair<std::string, std::string>>{
               {"a", "mfpm-corrected"}, {"b", "rkpm"}, {"c", "cspm"}})
        std::ofstream(sweep, std::ios::app)
            << "subsection Method " << label << "\n  set Kind = " << kind
            << "\n  set Number of particles = " << (quick ? 11 : 21) << "\n  set Sweep = " << values
            << "\nend\n";
      const unsigned int n_configurations = quick ? 12 : 150;
      const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
      for (const bool plots : {false, true})
      {
        if (!plots)
          setenv("PATH", "/nonexistent", 1);
        setenv("DEAL_II_NUM_THREADS", "1", 1);
        const double serial = process_seconds(sphfem, {"-q", sweep}, quick ? 1 : 3);
        unsetenv("DEAL_II_NUM_THREADS");
        const double shared = process_seconds(sphfem, {"-q", sweep}, quick ? 1 : 3);
        setenv("PATH", path.c_str(), 1);
        const std::string label = plots ? "sweep with plots" : "sweep computation";
        add_row(table, "sweep", label + " on the cores / one after another", n_configurations,
                shared, serial, shared / serial);
        std::cout << "  " << std::setw(16) << std::left << label << std::right << " "
                  << n_configurations << " spectra: " << shared << " s on the cores, " << serial
                  << " s one after another, ratio " << shared / serial << " (target at most 0.6)\n";
      }
      std::filesystem::remove_all(directory);
    }
  }
}

/// The elastic K and M as deal.II's step-8 assembles them on the same mesh, with the same
/// Gauss rule: FEValues per cell, the loop over i, j and the quadrature points, the rollers'
/// normal components as constraints, distribute_local_to_global into the global matrices
/// (the DoFs, the pattern and the constraints included).
template <int dim>
double
step_8_seconds(const Domain<dim>& domain, const unsigned int degree, const unsigned int cells)
{
  dealii::Triangulation<dim> triangulation;
  domain.make_mesh(triangulation, cells);
  const dealii::FESystem<dim> fe(dealii::FE_Q<dim>(degree), dim);
  const auto& elasticity = static_cast<const ElasticityEquation<dim>&>(*domain.equation);
  const double lambda = elasticity.lame_lambda(), mu = elasticity.lame_mu(), rho = domain.density;
  return seconds(
      [&] {
        dealii::DoFHandler<dim> dof_handler(triangulation);
        dof_handler.distribute_dofs(fe);
        dealii::AffineConstraints<double> constraints;
        for (unsigned int part = 0; part < 2 * dim; ++part)
        {
          std::vector<bool> normal(dim, false);
          normal[part / 2] = true;
          dealii::DoFTools::make_zero_boundary_constraints(dof_handler, part, constraints,
                                                           dealii::ComponentMask(normal));
        }
        constraints.close();
        dealii::DynamicSparsityPattern dsp(dof_handler.n_dofs());
        dealii::DoFTools::make_sparsity_pattern(dof_handler, dsp, constraints, false);
        dealii::SparsityPattern pattern;
        pattern.copy_from(dsp);
        dealii::SparseMatrix<double> stiffness(pattern), mass(pattern);
        const dealii::QGauss<dim> quadrature(degree + 1);
        dealii::FEValues<dim> values(fe, quadrature,
                                     dealii::update_values | dealii::update_gradients |
                                         dealii::update_JxW_values);
        const unsigned int n = fe.n_dofs_per_cell();
        dealii::FullMatrix<double> cell_stiffness(n, n), cell_mass(n, n);
        std::vector<dealii::types::global_dof_index> dofs(n);
        for (const auto& cell : dof_handler.active_cell_iterators())
        {
          cell_stiffness = 0;
          cell_mass = 0;
          values.reinit(cell);
          for (unsigned int i = 0; i < n; ++i)
          {
            const unsigned int a = fe.system_to_component_index(i).first;
            for (unsigned int j = 0; j < n; ++j)
            {
              const unsigned int b = fe.system_to_component_index(j).first;
              for (unsigned int q = 0; q < quadrature.size(); ++q)
              {
                const auto& grad_i = values.shape_grad(i, q);
                const auto& grad_j = values.shape_grad(j, q);
                cell_stiffness(i, j) +=
                    (grad_i[a] * grad_j[b] * lambda + grad_i[b] * grad_j[a] * mu +
                     (a == b ? grad_i * grad_j * mu : 0.0)) *
                    values.JxW(q);
                if (a == b)
                  cell_mass(i, j) +=
                      rho * values.shape_value(i, q) * values.shape_value(j, q) * values.JxW(q);
              }
            }
          }
          cell->get_dof_indices(dofs);
          constraints.distribute_local_to_global(cell_stiffness, dofs, stiffness);
          constraints.distribute_local_to_global(cell_mass, dofs, mass);
        }
      },
      3);
}

/// Assembly of the elastic K and M (the whole eigenproblem: the elimination of the rollers'
/// normal components, the element bound, the coordinates and components) against a
/// step-8-style FEValues loop on the same mesh (target: at most 1.0).
void elastic_assembly(Bench& bench)
{
  std::cout << "\nelastic K and M, sphfem's eigenproblem / a step-8-style FEValues loop:\n";
  const auto assembly_case = [&](const std::string& label, const auto& domain, const unsigned int p,
                                 const unsigned int cells) {
    FiniteElementSettings settings;
    settings.degree = p;
    settings.resolution = cells;
    using Model = FiniteElementModel<std::decay_t<decltype(domain)>::dimension>;
    const Model model(domain, settings);
    const double ours = seconds([&] { model.eigenproblem(); }, 3);
    const double reference = step_8_seconds(domain, p, cells);
    add_row(bench.table, "elastic assembly K and M", label,
            static_cast<unsigned int>(model.n_dofs()), ours, reference, ours / reference);
    std::cout << "  " << std::setw(16) << std::left << label << std::right
              << " DoFs=" << model.n_dofs() << ": " << ours << " s, step-8 loop " << reference
              << " s, ratio " << ours / reference << "\n";
  };
  assembly_case("2D FE_Q(1)", elastic_roller_box<2>(), 1, bench.quick ? 50 : 500);
  assembly_case("3D FE_Q(2)", elastic_roller_box<3>(), 2, bench.quick ? 4 : 12);
}

/// The 20 lowest modes of an elastic problem against a scalar one, each at the shift below its
/// domain's lowest exact mode: the scalar harness and its bare calls once; the elastic bare
/// calls, the harness without its probe and the whole harness interleaved, the best of two
/// where a run takes less than 10 s.
struct ElasticAgainstScalar
{
  double scalar, scalar_bare, bare, layer, harness;
};

template <int dim>
ElasticAgainstScalar elastic_against_scalar(const MatrixPair& elastic_problem,
                                            const Domain<dim>& elastic,
                                            const MatrixPair& scalar_problem,
                                            const Domain<dim>& scalar)
{
  const auto shift_of = [](const Domain<dim>& domain) {
    const double k1 = domain.exact_spectrum().wavenumber(1);
    return -0.5 * k1 * k1;
  };
  ArpackOptions without_probe;
  without_probe.resolve_multiplicities = false;
  ElasticAgainstScalar times;
  times.scalar = seconds([&] { arpack_eigenpairs(scalar_problem, 20, shift_of(scalar)); }, 1);
  times.scalar_bare = bare_arpack_seconds(scalar_problem, shift_of(scalar), 20);
  times.bare = times.layer = times.harness = std::numeric_limits<double>::max();
  for (unsigned int round = 0; round < 2 && (round == 0 || times.bare < 10); ++round)
  {
    times.bare = std::min(times.bare, bare_arpack_seconds(elastic_problem, shift_of(elastic), 20));
    times.layer = std::min(
        times.layer,
        seconds([&] { arpack_eigenpairs(elastic_problem, 20, shift_of(elastic), without_probe); },
                1));
    times.harness =
        std::min(times.harness,
                 seconds([&] { arpack_eigenpairs(elastic_problem, 20, shift_of(elastic)); }, 1));
  }
  return times;
}

/// The 20 lowest modes of elasticity on the roller box against the scalar membrane on the same
/// mesh (target: at most 3 times its time), and the harness without its probe for missed
/// copies against the same CHOLMOD and ArpackSolver calls made bare (target: at most 1.10),
/// the probe's cost beside it.
void elastic_lowest_modes(Bench& bench)
{
  std::cout << "\n20 lowest modes, elasticity on the roller box / the scalar membrane on the same "
               "mesh; elastic harness / bare CHOLMOD + ArpackSolver (assembly excluded):\n";
  const auto lowest_case = [&](const std::string& label, const auto& elastic, const unsigned int p,
                               const unsigned int cells) {
    constexpr int dim = std::decay_t<decltype(elastic)>::dimension;
    FiniteElementSettings settings;
    settings.degree = p;
    settings.resolution = cells;
    const Domain<dim> membrane;
    const auto scalar_problem = FiniteElementModel<dim>(membrane, settings).eigenproblem();
    const auto elastic_problem = FiniteElementModel<dim>(elastic, settings).eigenproblem();
    const auto [scalar, scalar_bare, bare, layer, harness] =
        elastic_against_scalar(elastic_problem, elastic, scalar_problem, membrane);
    add_row(bench.table, "elastic lowest 20 over scalar", label, elastic_problem.size(), harness,
            scalar, harness / scalar);
    add_row(bench.table, "elastic lowest 20 bare over scalar bare", label, elastic_problem.size(),
            bare, scalar_bare, bare / scalar_bare);
    add_row(bench.table, "elastic lowest 20 without probe", label, elastic_problem.size(), layer,
            bare, layer / bare);
    add_row(bench.table, "elastic lowest 20 probe", label, elastic_problem.size(), harness - layer,
            harness, (harness - layer) / harness);
    std::cout << "  " << std::setw(16) << std::left << label << std::right
              << " elastic DoFs=" << elastic_problem.size() << ": " << harness
              << " s, the membrane's " << scalar_problem.size() << " DoFs " << scalar
              << " s, ratio " << harness / scalar << " (the bare calls " << bare << " s and "
              << scalar_bare << " s, ratio " << bare / scalar_bare << "); without the probe "
              << layer << " s, bare " << bare << " s, ratio " << layer / bare << "; the probe "
              << harness - layer << " s\n";
  };
  lowest_case("2D FE_Q(1)", elastic_roller_box<2>(), 1, bench.quick ? 50 : 707);
  lowest_case("3D FE_Q(2)", elastic_roller_box<3>(), 2, bench.quick ? 4 : 20);
}

/// The 20 lowest modes of the nested classical form and of the direct form on MFPM on the roller
/// square's lattice (h = 1.3 dx, mirrored) against the scalar MFPM spectrum of the same lattice
/// (its defaults; target: at most 3 times its time), and the elastic harness without its probe
/// against the same factorisation (CHOLMOD; UMFPACK for the direct form's unsymmetric rows) and
/// ArpackSolver calls made bare (target: at most 1.10).
void elastic_particles_lowest_modes(Bench& bench)
{
  std::cout << "\n20 lowest modes, elastic particle forms on the roller square's lattice / "
               "scalar MFPM on the same lattice; harness / bare calls (assembly excluded):\n";
  const unsigned int edge = bench.quick ? 51 : 317;
  const Domain<2> membrane;
  const Domain<2> elastic = elastic_roller_box<2>();
  const auto scalar_problem = create_method<2>("mfpm")->eigenproblem(membrane, edge - 1);
  // As in elastic-particles-roller.prm: h = 1.3 dx, mirror ghosts at the rollers (cut faces
  // leave the nested forms zero-energy modes at the shift, which ARPACK cannot separate).
  for (const auto& [label, kind, form] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"sph-classical nested", "sph-classical", "nested"}, {"mfpm direct", "mfpm", "direct"}})
  {
    const auto elastic_problem = create_method<2>(kind, {{"Smoothing length ratio", "1.3"},
                                                         {"Boundary treatment", "mirror"},
                                                         {"Elastic form", form}})
                                     ->eigenproblem(elastic, edge - 1);
    const auto [scalar, scalar_bare, bare, layer, harness] =
        elastic_against_scalar(elastic_problem, elastic, scalar_problem, membrane);
    add_row(bench.table, "elastic particles lowest 20 over scalar mfpm", label,
            elastic_problem.size(), harness, scalar, harness / scalar);
    add_row(bench.table, "elastic particles lowest 20 without probe", label, elastic_problem.size(),
            layer, bare, layer / bare);
    std::cout << "  " << label << ", " << edge << " x " << edge << " particles: elastic "
              << elastic_problem.size() << " unknowns " << harness << " s, scalar MFPM "
              << scalar_problem.size() << " unknowns " << scalar << " s, ratio " << harness / scalar
              << " (target 3; the bare calls " << bare << " s and " << scalar_bare << " s, ratio "
              << bare / scalar_bare << "); without the probe " << layer << " s, bare " << bare
              << " s, ratio " << layer / bare << " (target 1.10)\n";
  }
}

/// Every benchmark by the name --only takes, in the order they run.
const std::vector<std::tuple<std::string, std::string, void (*)(Bench&)>>& benchmarks()
{
  static const std::vector<std::tuple<std::string, std::string, void (*)(Bench&)>> all = {
      {"particle-assembly",
       "operator assembly per particle, every particle kind, on the bar and the square",
       &particle_assembly},
      {"assembly-instructions",
       "instructions per particle of the 2D particle assembly, by callgrind",
       &assembly_instructions},
      {"dense-spectrum", "the dense harness against the bare LAPACK call", &dense_spectrum},
      {"arpack-bar", "ARPACK, the 20 lowest modes of the bar", &arpack_bar},
      {"arpack-particles-2d", "ARPACK, the 20 lowest modes of particle kinds on the square",
       &arpack_particles_2d},
      {"convergence-sweep", "a convergence sweep of every 1D method", &convergence_sweep},
      {"fe-assembly", "assembly of K and M against MatrixCreator", &fe_assembly},
      {"spline-assembly", "B-spline assembly against FE_Q at equal unknowns", &spline_assembly},
      {"lowest-modes", "the 20 lowest modes in 2D and 3D against the bare calls", &lowest_modes},
      {"elastic-assembly", "elastic K and M against a step-8-style loop", &elastic_assembly},
      {"elastic-lowest-modes",
       "elasticity's 20 lowest modes against the membrane's and the bare calls",
       &elastic_lowest_modes},
      {"elastic-particles-lowest-modes",
       "the nested and direct forms' 20 lowest modes against scalar MFPM and the bare calls",
       &elastic_particles_lowest_modes},
      {"highest-eigenvalue", "the highest eigenvalue (dt_crit) of 1e5 DoFs",
       &highest_eigenvalue_case},
      {"central-difference", "explicit time steps against the bare product", &central_difference},
      {"start-up", "start-up of whole processes against loading the libraries", &start_up},
  };
  return all;
}
} // namespace

int main(int argc, char** argv)
{
  // Each line as soon as it is measured, also into a pipe or a file.
  std::cout << std::unitbuf;
  bool quick = false;
  std::string output = "benchmarks.csv";
  std::vector<std::string> only;
  const auto usage = [] {
    std::cerr << "usage: sphfem-bench [--quick] [--only NAME[,NAME...]] [--output FILE]\n"
                 "benchmarks:\n";
    for (const auto& [name, description, run] : benchmarks())
      std::cerr << "  " << std::setw(32) << std::left << name << description << "\n";
    return 2;
  };
  for (int k = 1; k < argc; ++k)
  {
    const std::string argument = argv[k];
    if (argument == "--quick")
      quick = true;
    else if (argument == "--exit")
      // The floor of the start-up measurement: the libraries loaded, nothing done.
      return 0;
    else if (argument == "--output" && k + 1 < argc)
      output = argv[++k];
    else if (argument == "--only" && k + 1 < argc)
    {
      for (const auto& name : dealii::Utilities::split_string_list(argv[++k]))
      {
        if (std::none_of(benchmarks().begin(), benchmarks().end(),
                         [&](const auto& entry) { return std::get<0>(entry) == name; }))
        {
          std::cerr << "sphfem-bench: no benchmark '" << name << "'\n";
          return usage();
        }
        only.push_back(name);
      }
    }
    else
      return usage();
  }

  CsvTable table({"benchmark", "method", "N", "seconds", "per_unit", "ratio"});
  std::cout << "sphfem-bench on " << machine() << "\n" << std::setprecision(4);
  char self[4096] = {};
  const ssize_t length = readlink("/proc/self/exe", self, sizeof(self) - 1);
  Bench bench{table, quick, length > 0 ? std::string(self, length) : std::string(argv[0])};
  for (const auto& [name, description, run] : benchmarks())
    if (only.empty() || std::find(only.begin(), only.end(), name) != only.end())
      run(bench);

  std::ofstream(output) << table.str();
  std::cout << "\nwrote " << output << "\n";
  return 0;
}
