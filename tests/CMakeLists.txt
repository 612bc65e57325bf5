find_package(GTest 1.10 REQUIRED)
include(GoogleTest)

# Library tests: closed forms, rates, reproductions, on the library's classes directly.
file(GLOB UNIT_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cc")
add_executable(sphfem-unit-tests ${UNIT_TEST_SOURCES} test_main.cc)
target_link_libraries(sphfem-unit-tests sphfem-library GTest::gtest)
deal_ii_setup_target(sphfem-unit-tests)
gtest_discover_tests(sphfem-unit-tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "unit/")

# The library tests that need two MPI ranks (TwoRanks.*, skipped on one), under mpirun.
find_program(SPHFEM_MPIRUN NAMES mpirun)
if(SPHFEM_MPIRUN)
  add_test(NAME mpi/two-ranks
    COMMAND ${SPHFEM_MPIRUN} -np 2 --oversubscribe $<TARGET_FILE:sphfem-unit-tests>
            --gtest_filter=TwoRanks.*)
  # Open MPI refuses to start as root without these two variables (containers, CI).
  set_tests_properties(mpi/two-ranks PROPERTIES
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()

# Run tests: the sphfem executable on parameter files, judged by exit code, messages and
# the files it writes. They only start the program, so they need neither deal.II nor MPI.
file(GLOB RUN_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/run/*.cc")
add_executable(sphfem-run-tests ${RUN_TEST_SOURCES})
# zlib reads the VTU files the runs write back.
find_package(ZLIB REQUIRED)
target_link_libraries(sphfem-run-tests GTest::gtest_main nlohmann_json::nlohmann_json ZLIB::ZLIB)
target_compile_features(sphfem-run-tests PRIVATE cxx_std_17)
target_compile_definitions(sphfem-run-tests PRIVATE
  SPHFEM_EXECUTABLE="$<TARGET_FILE:sphfem>"
  SPHFEM_BENCH_EXECUTABLE="$<TARGET_FILE:sphfem-bench>"
  SPHFEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(sphfem-run-tests sphfem sphfem-bench)
gtest_discover_tests(sphfem-run-tests DISCOVERY_MODE PRE_TEST TEST_PREFIX "run/")
