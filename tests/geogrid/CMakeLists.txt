# tests/geogrid/: products, micromechanics and geometry of study/geogrid/.
add_executable(geogrid_tests
  product_table_test.cc
  micromechanics_test.cc
  tx_geogrid_test.cc
  tx_patches_test.cc
  install_geogrid_test.cc
)
target_link_libraries(geogrid_tests PRIVATE interlock_geogrid GTest::gtest_main)
gtest_discover_tests(geogrid_tests DISCOVERY_TIMEOUT 60)

# The rib tensile virtual test and the shipped calibration studies (real DEM, NLopt, HDF5).
add_executable(rib_tensile_tests rib_tensile_test.cc rib_validity_test.cc)
target_link_libraries(rib_tensile_tests PRIVATE interlock_study GTest::gtest_main)
target_compile_definitions(rib_tensile_tests PRIVATE INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(rib_tensile_tests DISCOVERY_TIMEOUT 60)
