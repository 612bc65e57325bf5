#pragma once

namespace sphfem
{
/// The release number, from CMakeLists.txt.
extern const char* const version;
/// `git describe` of the sources at build time ("unknown" outside a git checkout).
extern const char* const git_revision;
} // namespace sphfem
