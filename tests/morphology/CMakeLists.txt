# tests/morphology/: clump templates (study/clumps/) and their shape indices (study/morphology/).
# Everything here runs in a few seconds: silhouettes are rendered at 200-400 pixels.
add_executable(morphology_tests
  clump_template_test.cc
  template_json_test.cc
  outline_test.cc
  angularity_test.cc
  morphology_test.cc
  template_match_test.cc
)
target_link_libraries(morphology_tests PRIVATE interlock_morphology GTest::gtest_main)
# template_json_test.cc reads the templates of configs/repose-round-unit-*.json.
target_compile_definitions(morphology_tests PRIVATE INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(morphology_tests DISCOVERY_TIMEOUT 60)

# repose_tests: the angle-of-repose virtual test (study/virtual_tests/repose_test.h), its heap
# surface fit and clump scene helpers; small DEM heaps, about half a minute in all.
add_executable(repose_tests repose_test.cc)
target_link_libraries(repose_tests PRIVATE interlock_study GTest::gtest_main)
target_compile_definitions(repose_tests PRIVATE INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(repose_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
