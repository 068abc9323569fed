# tests/app/: the `interlock` executable run as a user runs it — bad input and exit codes, the
# store, resume after kill -9, validity of runs, and MPI faults under a real mpirun.
add_executable(cli_tests
  cli_resume_test.cc
  cli_store_test.cc
  cli_cache_test.cc
  cli_input_test.cc
  cli_design_space_test.cc
  cli_describe_test.cc
  cli_validity_test.cc
  mpi_fault_test.cc
)
target_link_libraries(cli_tests PRIVATE interlock_study interlock_study_report GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE INTERLOCK_CLI="$<TARGET_FILE:interlock>"
                           INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# mpirun for the MPI test (OpenMPI from scripts/setup-deps); empty if MPI was not found.
find_package(MPI COMPONENTS CXX)
target_compile_definitions(cli_tests PRIVATE INTERLOCK_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(cli_tests interlock)
gtest_discover_tests(cli_tests DISCOVERY_TIMEOUT 60)

# The shipped schemas of the tests' parameters (configs/schema/tests/) equal what
# `interlock describe` writes from the declarations: a stale or missing one fails here.
add_test(NAME test_schemas_up_to_date
         COMMAND ${CMAKE_COMMAND} -DINTERLOCK=$<TARGET_FILE:interlock>
                 -DSHIPPED=${PROJECT_SOURCE_DIR}/configs/schema/tests
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/test_schemas
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_test_schemas.cmake)
