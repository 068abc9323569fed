# tests/geogrid_lab/: the geogrid lab tests of thesis §4.4.4 (study/virtual_tests/flexural_test.h,
# compression_test.h). GTest and GoogleTest come from tests/CMakeLists.txt.
add_executable(geogrid_lab_tests geogrid_lab_test.cc lab_validity_test.cc)
target_link_libraries(geogrid_lab_tests PRIVATE interlock_study GTest::gtest_main)
gtest_discover_tests(geogrid_lab_tests DISCOVERY_TIMEOUT 60)
