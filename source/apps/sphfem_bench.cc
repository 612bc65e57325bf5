// sphfem-bench: how fast the harness is, measured against what it is built on, in one process.
//
//   sphfem-bench [--quick] [--output FILE]
//
// prints a table and writes benchmarks.csv (or FILE): operator assembly per particle for every
// particle kind with its fitted exponent, the dense spectrum against the bare LAPACK call on the
// same matrix, ARPACK's 20 lowest modes with its exponent, and a convergence sweep of every
// method. --quick runs small sizes only (seconds), to check that the program works.

#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/domain.h>
#include <sphfem/core/exact_spectrum.h>
#include <sphfem/core/method.h>
#include <sphfem/core/static_problem.h>
#include <sphfem/output/csv_table.h>
#include <sphfem/output/run_record.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/solvers/arpack_eigensolver.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/solvers/matrix_tools.h>
#include <sphfem/sph/particle_method.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/lac/lapack_templates.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <thread>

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
} // namespace

int main(int argc, char** argv)
{
  bool quick = false;
  std::string output = "benchmarks.csv";
  for (int k = 1; k < argc; ++k)
  {
    const std::string argument = argv[k];
    if (argument == "--quick")
      quick = true;
    else if (argument == "--output" && k + 1 < argc)
      output = argv[++k];
    else
    {
      std::cerr << "usage: sphfem-bench [--quick] [--output FILE]\n";
      return 2;
    }
  }

  CsvTable table({"benchmark", "method", "N", "seconds", "per_unit", "ratio"});
  std::cout << "sphfem-bench on " << machine() << "\n" << std::setprecision(4);
  const Domain<1> bar;
  const double length = bar.edge_lengths[0];

  // 1. Operator assembly per particle, every particle kind; the cost should grow like N.
  const std::vector<double> assembly_sizes =
      quick ? std::vector<double>{1e3, 1e4} : std::vector<double>{1e3, 1e4, 1e5, 1e6};
  std::cout << "\noperator assembly (D1 and D2), seconds per particle:\n";
  for (const auto& [name, kind] : MethodRegistry<1>::entries())
  {
    if (name == "fem")
      continue;
    const auto method = create_method<1>(name);
    const auto& particles_method = dynamic_cast<const ParticleMethod&>(*method);
    std::vector<double> times;
    std::cout << "  " << std::setw(16) << std::left << name << std::right;
    for (const double n : assembly_sizes)
    {
      const ParticleSet particles = particles_method.particle_settings().make_particles(length, n);
      // Best of two at least: the first touch of fresh memory at N = 1e6 costs as much again.
      const double t =
          seconds([&] { particles_method.operators(particles, length); }, n >= 1e6 ? 2 : 3);
      times.push_back(t);
      table.new_row()
          .add("assembly")
          .add(name)
          .add(static_cast<unsigned int>(n))
          .add(t)
          .add(t / n)
          .add(std::nan(""));
      std::cout << "  N=" << n << ": " << t / n;
    }
    const double exponent = fitted_exponent(assembly_sizes, times);
    table.new_row()
        .add("assembly exponent")
        .add(name)
        .add(0u)
        .add(std::nan(""))
        .add(std::nan(""))
        .add(exponent);
    std::cout << "  exponent " << exponent << "\n";
  }

  // 2. The whole dense harness against the bare LAPACK call on the same matrix.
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
      table.new_row()
          .add("dense spectrum")
          .add(label)
          .add(problem.size())
          .add(harness)
          .add(bare)
          .add(harness / bare);
      std::cout << "  " << std::setw(16) << std::left << label << std::right
                << " N=" << problem.size() << ": " << harness << " s, " << driver << " " << bare
                << " s, ratio " << harness / bare << "\n";
    }

  // 3. ARPACK: the 20 lowest modes.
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
      table.new_row()
          .add("arpack lowest 20")
          .add(kind)
          .add(problem.size())
          .add(t)
          .add(t / n)
          .add(std::nan(""));
      std::cout << "  " << std::setw(16) << std::left << kind << std::right
                << " N=" << problem.size() << ": " << t << " s\n";
    }
    if (times.size() > 1)
    {
      const double exponent = fitted_exponent(arpack_sizes, times);
      table.new_row()
          .add("arpack exponent")
          .add(kind)
          .add(0u)
          .add(std::nan(""))
          .add(std::nan(""))
          .add(exponent);
      std::cout << "  " << kind << " exponent " << exponent << "\n";
    }
  }

  // 4. A convergence sweep of every method: both static cases, 16 to 65536 intervals.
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
    table.new_row()
        .add("convergence sweep")
        .add(name)
        .add(quick ? 256u : 65536u)
        .add(t)
        .add(std::nan(""))
        .add(std::nan(""));
    std::cout << "  " << std::setw(16) << std::left << name << std::right << " " << t << " s\n";
  }

  std::ofstream(output) << table.str();
  std::cout << "\nwrote " << output << "\n";
  return 0;
}
