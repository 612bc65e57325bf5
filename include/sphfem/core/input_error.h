#pragma once

#include <stdexcept>

namespace sphfem
{
/// A mistake in what the user gave sphfem (parameter file, command line, output directory).
/// The message names the file, the line or entry and what is allowed; the program prints it as
/// one line and exits with code 2 without writing any output.
class InputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};
} // namespace sphfem
