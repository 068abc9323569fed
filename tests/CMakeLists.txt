find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(engine_tests
  engine/smoke_test.cc
)
target_link_libraries(engine_tests PRIVATE interlock_study GTest::gtest_main)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)
