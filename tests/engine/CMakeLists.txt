# tests/engine/: unit tests of the engine (engine/), physics validation against closed-form
# results (validation/), and a slow packing validation under the `long` label. They link the
# engine, its scenes and the lab metrics only: no study machinery.
add_executable(engine_tests
  neighbor_search_test.cc
  spatial_order_test.cc
  snapshot_test.cc
  determinism_test.cc
  bad_input_test.cc
  walls_test.cc
  anomaly_test.cc
  domain_test.cc
  world_edit_test.cc
  local_damping_test.cc
  bond_break_test.cc
  linear_contact_x2_test.cc
  shear_rotation_test.cc
  contact_lanes_test.cc
  free_rotation_test.cc
  clump_lanes_test.cc
  bond_lanes_test.cc
  format_test.cc
)
target_link_libraries(engine_tests PRIVATE interlock_scenes interlock_lab_metrics GTest::gtest_main)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)

# Physics validation against closed-form results (Chung & Ooi 2011 impacts, free fall, energy
# and momentum conservation). Each test runs in seconds.
add_executable(engine_validation_tests
  validation/impact_test.cc
  validation/free_fall_test.cc
  validation/energy_conservation_test.cc
  validation/periodic_momentum_test.cc
  validation/parallel_bond_test.cc
  validation/clump_test.cc
  validation/rolling_resistance_test.cc
)
# Eigen solves the discrete chain's eigenproblem, the reference for its natural frequency.
find_package(Eigen3 REQUIRED NO_MODULE)
target_link_libraries(engine_validation_tests PRIVATE interlock_scenes interlock_lab_metrics GTest::gtest_main
                      Eigen3::Eigen)
gtest_discover_tests(engine_validation_tests DISCOVERY_TIMEOUT 60)

# Slow validation (minutes): random packings poured under gravity. Excluded from quick runs with
# `ctest -LE long`; run alone with `ctest -L long`.
add_executable(engine_long_tests
  validation/packing_test.cc
)
target_link_libraries(engine_long_tests PRIVATE interlock_scenes interlock_lab_metrics GTest::gtest_main)
add_test(NAME engine_long_tests COMMAND engine_long_tests)
set_tests_properties(engine_long_tests PROPERTIES LABELS long TIMEOUT 3600)

