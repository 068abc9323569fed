# The study runner end to end: configs, search, store, reports, the CLI and resume after kill -9.
add_executable(runner_tests
  study_runner_test.cc
  cli_resume_test.cc
  cli_store_test.cc
  optimize_stages_test.cc
  cli_input_test.cc
  mpi_fault_test.cc
  cli_validity_test.cc
  repose_validity_test.cc
  surrogate_study_test.cc
)
target_link_libraries(runner_tests PRIVATE interlock_study interlock_reports GTest::gtest_main)
target_compile_definitions(runner_tests PRIVATE INTERLOCK_CLI="$<TARGET_FILE:interlock>"
                           INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# mpirun for the MPI test (OpenMPI from scripts/setup-deps); empty if MPI was not found.
find_package(MPI COMPONENTS CXX)
target_compile_definitions(runner_tests PRIVATE INTERLOCK_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(runner_tests interlock)
gtest_discover_tests(runner_tests DISCOVERY_TIMEOUT 60)
