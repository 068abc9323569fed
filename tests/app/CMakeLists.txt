# tests/app/: the `interlock` executable run as a user runs it — bad input and exit codes, the
# store, resume after kill -9, validity of runs, and MPI faults under a real mpirun.
add_executable(cli_tests
  cli_resume_test.cc
  cli_store_test.cc
  cli_input_test.cc
  cli_design_space_test.cc
  cli_validity_test.cc
  mpi_fault_test.cc
)
target_link_libraries(cli_tests PRIVATE interlock_study interlock_reports GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE INTERLOCK_CLI="$<TARGET_FILE:interlock>"
                           INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# mpirun for the MPI test (OpenMPI from scripts/setup-deps); empty if MPI was not found.
find_package(MPI COMPONENTS CXX)
target_compile_definitions(cli_tests PRIVATE INTERLOCK_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(cli_tests interlock)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)
