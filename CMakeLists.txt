cmake_minimum_required(VERSION 3.18)

# deal.II must be found before project(): it sets the compiler and its flags.
find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})

# sphfem relies on these deal.II interfaces: LAPACK (dense spectra), ARPACK (partial
# spectra), Trilinos (distributed matrices) and UMFPACK (sparse direct solves).
foreach(feature LAPACK ARPACK TRILINOS UMFPACK)
  if(NOT DEAL_II_WITH_${feature})
    message(FATAL_ERROR
      "sphfem needs deal.II configured with ${feature}, but the deal.II ${DEAL_II_PACKAGE_VERSION} "
      "found at ${DEAL_II_PATH} has DEAL_II_WITH_${feature}=OFF. Install Debian's libdeal.ii-dev "
      "or rebuild deal.II with -DDEAL_II_WITH_${feature}=ON.")
  endif()
endforeach()

deal_ii_initialize_cached_variables()
project(sphfem VERSION 0.1.0 LANGUAGES CXX)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
# CHOLMOD (SuiteSparse, which deal.II's UMFPACK comes with) factorises the positive definite
# shifted matrices of the lowest modes.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)

# The git revision is refreshed at every build, not only at configure time, so that
# run.json names the code that produced it. The script writes the source only when the
# revision changed, so an unchanged revision rebuilds nothing.
set(SPHFEM_REVISION_SOURCE "${CMAKE_BINARY_DIR}/generated/revision.cc")
file(WRITE "${CMAKE_BINARY_DIR}/write_revision.cmake" [==[
execute_process(
  COMMAND git describe --always --dirty --abbrev=12
  WORKING_DIRECTORY "${SOURCE_DIR}"
  OUTPUT_VARIABLE revision
  OUTPUT_STRIP_TRAILING_WHITESPACE
  ERROR_QUIET
  RESULT_VARIABLE status)
if(NOT status EQUAL 0 OR revision STREQUAL "")
  set(revision "unknown")
endif()
set(content "#include <sphfem/core/version.h>\nnamespace sphfem\n{\nconst char* const version = \"${VERSION}\";\nconst char* const git_revision = \"${revision}\";\n} // namespace sphfem\n")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old_content)
endif()
if(NOT "${old_content}" STREQUAL "${content}")
  file(WRITE "${OUTPUT}" "${content}")
endif()
]==])
add_custom_target(sphfem-revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${SPHFEM_REVISION_SOURCE}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_BINARY_DIR}/write_revision.cmake
  BYPRODUCTS ${SPHFEM_REVISION_SOURCE}
  COMMENT "Recording the sphfem version and git revision")

# The modules are layers that the linker checks (lethe's library per module): each is also
# linked on its own as a shared library against the modules below it only, with
# --no-undefined, so that a call from a module into one above it (an include the wrong way)
# fails the build. The programs link one shared library of every module's objects, which loads
# as fast as one library does (the modules linked separately would double the start-up: the
# dynamic loader resolves their deal.II symbols once per library). Shared, so that every method
# kind's, study's and equation's self-registration is linked into every program.
set(SPHFEM_MODULES core equations kernels particles output solvers sph fem studies driver)
set(SPHFEM_MODULE_DEPENDENCIES_core)
set(SPHFEM_MODULE_DEPENDENCIES_equations core)
set(SPHFEM_MODULE_DEPENDENCIES_kernels core)
set(SPHFEM_MODULE_DEPENDENCIES_particles core)
set(SPHFEM_MODULE_DEPENDENCIES_output core)
set(SPHFEM_MODULE_DEPENDENCIES_solvers core)
set(SPHFEM_MODULE_DEPENDENCIES_sph core kernels particles output solvers)
set(SPHFEM_MODULE_DEPENDENCIES_fem core output solvers)
set(SPHFEM_MODULE_DEPENDENCIES_studies core kernels output solvers)
set(SPHFEM_MODULE_DEPENDENCIES_driver core output)
set(SPHFEM_OBJECTS)
foreach(module ${SPHFEM_MODULES})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/source/${module}/*.cc")
  if(module STREQUAL "core")
    list(APPEND sources ${SPHFEM_REVISION_SOURCE})
  endif()
  add_library(sphfem-${module}-objects OBJECT ${sources})
  set_target_properties(sphfem-${module}-objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(sphfem-${module}-objects PUBLIC "${CMAKE_SOURCE_DIR}/include")
  target_include_directories(sphfem-${module}-objects PRIVATE "${CHOLMOD_INCLUDE_DIR}")
  target_link_libraries(sphfem-${module}-objects Eigen3::Eigen nlohmann_json::nlohmann_json)
  target_compile_features(sphfem-${module}-objects PUBLIC cxx_std_17)
  # deal_ii_setup_target uses the plain signature, so every call here does too.
  deal_ii_setup_target(sphfem-${module}-objects)
  list(APPEND SPHFEM_OBJECTS $<TARGET_OBJECTS:sphfem-${module}-objects>)

  # The layer check.
  add_library(sphfem-layer-${module} SHARED $<TARGET_OBJECTS:sphfem-${module}-objects>)
  set(dependencies)
  foreach(dependency ${SPHFEM_MODULE_DEPENDENCIES_${module}})
    list(APPEND dependencies sphfem-layer-${dependency})
  endforeach()
  target_link_libraries(sphfem-layer-${module} ${dependencies} Eigen3::Eigen
                        nlohmann_json::nlohmann_json ${CHOLMOD_LIBRARY})
  target_link_options(sphfem-layer-${module} PRIVATE "LINKER:--no-undefined")
  deal_ii_setup_target(sphfem-layer-${module})
endforeach()
add_dependencies(sphfem-core-objects sphfem-revision)

add_library(sphfem-library SHARED ${SPHFEM_OBJECTS})
set_target_properties(sphfem-library PROPERTIES OUTPUT_NAME sphfem)
target_include_directories(sphfem-library PUBLIC "${CMAKE_SOURCE_DIR}/include")
target_include_directories(sphfem-library PRIVATE "${CHOLMOD_INCLUDE_DIR}")
target_link_libraries(sphfem-library Eigen3::Eigen nlohmann_json::nlohmann_json
                      ${CHOLMOD_LIBRARY})
target_compile_features(sphfem-library PUBLIC cxx_std_17)
deal_ii_setup_target(sphfem-library)

add_executable(sphfem source/apps/main.cc)
target_link_libraries(sphfem sphfem-library)
deal_ii_setup_target(sphfem)

# Benchmarks print ratios against the libraries underneath, measured in the same process.
add_executable(sphfem-bench source/apps/sphfem_bench.cc)
target_include_directories(sphfem-bench PRIVATE "${CHOLMOD_INCLUDE_DIR}")
target_link_libraries(sphfem-bench sphfem-library ${CHOLMOD_LIBRARY})
deal_ii_setup_target(sphfem-bench)

enable_testing()
add_subdirectory(tests)
