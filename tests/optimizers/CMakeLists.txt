# Unit tests of optimizers/: design spaces, designs of experiments, replicate statistics and
# real NLopt searches (no mocks; each search takes milliseconds).
add_executable(optimizer_tests
  design_space_test.cc
  doe_test.cc
  replicate_stats_test.cc
  search_options_test.cc
  nlopt_search_test.cc
  gaussian_process_test.cc
  least_squares_uncertainty_test.cc
  expected_improvement_test.cc
  surrogate_search_test.cc
)
target_link_libraries(optimizer_tests PRIVATE interlock_optimizers GTest::gtest_main)
gtest_discover_tests(optimizer_tests DISCOVERY_TIMEOUT 60)
