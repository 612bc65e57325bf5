# Shared by scripts/run and scripts/test: install what is missing, configure, build.
# Sourced, not executed.

set -euo pipefail

project_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir="$project_dir/build"

# Debian packages the build and the tests need. libopenblas0 gives LAPACK its speed
# through Debian's alternatives; libsuitesparse-dev brings CHOLMOD; nlohmann-json3-dev writes
# run.json; mpi-default-bin brings mpirun for the MPI run test; zlib1g-dev lets the run tests
# read back the VTU files; valgrind lets sphfem-bench count instructions (callgrind).
required_packages=(
  cmake g++ make ccache
  libdeal.ii-dev libeigen3-dev libsuitesparse-dev nlohmann-json3-dev libgtest-dev zlib1g-dev
  libopenblas0 gnuplot-nox numdiff mpi-default-bin valgrind
)

install_missing_packages() {
  local missing=()
  for package in "${required_packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$package")
    fi
  done
  [ ${#missing[@]} -eq 0 ] && return 0

  echo "sphfem: installing missing Debian packages: ${missing[*]}"
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || {
      echo "sphfem: need root or sudo to install: ${missing[*]}" >&2
      exit 1
    }
    sudo=(sudo)
  fi
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
    apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

configure_and_build() {
  if [ ! -f "$build_dir/CMakeCache.txt" ]; then
    cmake -S "$project_dir" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
  fi
  cmake --build "$build_dir" --parallel 2
}
