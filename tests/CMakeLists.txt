find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(engine_tests
  engine/neighbor_search_test.cc
  engine/spatial_order_test.cc
  engine/snapshot_test.cc
  engine/determinism_test.cc
  engine/bad_input_test.cc
  engine/walls_test.cc
  engine/anomaly_test.cc
  engine/domain_test.cc
  engine/world_edit_test.cc
  engine/local_damping_test.cc
  engine/bond_break_test.cc
  engine/linear_contact_x2_test.cc
  engine/shear_rotation_test.cc
  engine/contact_lanes_test.cc
  engine/free_rotation_test.cc
  engine/clump_lanes_test.cc
  engine/bond_lanes_test.cc
)
target_link_libraries(engine_tests PRIVATE interlock_study GTest::gtest_main)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)

# Physics validation against closed-form results (Chung & Ooi 2011 impacts, free fall, energy
# and momentum conservation). Each test runs in seconds.
add_executable(engine_validation_tests
  engine/validation/impact_test.cc
  engine/validation/free_fall_test.cc
  engine/validation/energy_conservation_test.cc
  engine/validation/periodic_momentum_test.cc
  engine/validation/parallel_bond_test.cc
  engine/validation/clump_test.cc
  engine/validation/rolling_resistance_test.cc
)
# Eigen solves the discrete chain's eigenproblem, the reference for its natural frequency.
find_package(Eigen3 REQUIRED NO_MODULE)
target_link_libraries(engine_validation_tests PRIVATE interlock_study GTest::gtest_main
                      Eigen3::Eigen)
gtest_discover_tests(engine_validation_tests DISCOVERY_TIMEOUT 60)

# Slow validation (minutes): random packings poured under gravity. Excluded from quick runs with
# `ctest -LE long`; run alone with `ctest -L long`.
add_executable(engine_long_tests
  engine/validation/packing_test.cc
)
target_link_libraries(engine_long_tests PRIVATE interlock_study GTest::gtest_main)
add_test(NAME engine_long_tests COMMAND engine_long_tests)
set_tests_properties(engine_long_tests PROPERTIES LABELS long TIMEOUT 3600)

# Component test folders own their CMakeLists.txt.
foreach(component study optimizers runner geogrid geogrid_lab morphology gradation cyclic reports fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt AND
     NOT component IN_LIST INTERLOCK_SKIP_COMPONENTS)
    add_subdirectory(${component})
  endif()
endforeach()
