# tests/cyclic/: the cyclic plate test's parts — rut-curve fits, layer measurements, parameter
# checks (seconds) — and, under the `long` label, a whole small specimen prepared and loaded.
add_executable(cyclic_tests
  rut_fit_test.cc
  compaction_monitor_test.cc
  settled_porosity_match_test.cc
  layer_metrics_test.cc
  cyclic_plate_check_test.cc
  cyclic_plate_estimate_test.cc
  giroud_han_test.cc
  specimen_keys_test.cc
  cyclic_validity_test.cc
)
target_link_libraries(cyclic_tests PRIVATE interlock_study GTest::gtest_main)
target_compile_definitions(cyclic_tests PRIVATE INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(cyclic_tests DISCOVERY_TIMEOUT 60)

add_executable(cyclic_long_tests
  cyclic_plate_run_test.cc
)
target_link_libraries(cyclic_long_tests PRIVATE interlock_study GTest::gtest_main)
add_test(NAME cyclic_long_tests COMMAND cyclic_long_tests)
set_tests_properties(cyclic_long_tests PROPERTIES LABELS long TIMEOUT 3600)
