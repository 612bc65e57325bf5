#pragma once

namespace sphfem
{
/// Sets the BLAS's own thread count while it lives and restores the count it found. OpenBLAS
/// (Debian's default BLAS) is asked through its openblas_set_num_threads, looked up at run time;
/// with any other BLAS this does nothing.
class BlasThreads
{
public:
  explicit BlasThreads(int threads);
  ~BlasThreads();
  BlasThreads(const BlasThreads&) = delete;
  BlasThreads& operator=(const BlasThreads&) = delete;

  /// Whether the BLAS lets its thread count be set (it is OpenBLAS).
  static bool settable();

private:
  int previous = 0;
};
} // namespace sphfem
