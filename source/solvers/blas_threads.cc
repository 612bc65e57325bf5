#include <sphfem/solvers/blas_threads.h>

#include <dlfcn.h>

namespace sphfem
{
namespace
{
using SetThreads = void (*)(int);
using GetThreads = int (*)();

/// OpenBLAS's functions, where the BLAS the process loaded is OpenBLAS.
struct OpenBlas
{
  SetThreads set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  GetThreads get = reinterpret_cast<GetThreads>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
};

const OpenBlas& openblas()
{
  static const OpenBlas functions;
  return functions;
}
} // namespace

bool BlasThreads::settable()
{
  return openblas().set != nullptr && openblas().get != nullptr;
}

BlasThreads::BlasThreads(const int threads)
{
  if (!settable())
    return;
  previous = openblas().get();
  openblas().set(threads);
}

BlasThreads::~BlasThreads()
{
  if (previous > 0)
    openblas().set(previous);
}
} // namespace sphfem
