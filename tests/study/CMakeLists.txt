# tests/study/: study-layer unit tests. GTest and GoogleTest come from tests/CMakeLists.txt.

# config_tests: JSON loading, the schema validator, the study schema and its semantic rules,
# and the shipped example configs.
add_executable(config_tests
  config_file_test.cc
  config_schema_validator_test.cc
  config_schema_suite_test.cc
  config_study_parser_test.cc
  config_examples_test.cc
  json_limits_test.cc
)
target_link_libraries(config_tests PRIVATE interlock_config GTest::gtest_main)
# Tests read the shipped examples from the source tree; the official JSON Schema test suite is
# a Debian package (json-schema-test-suite) and its test skips itself when it is absent.
target_compile_definitions(config_tests PRIVATE
  INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  INTERLOCK_JSON_SCHEMA_SUITE_DIR="/usr/share/json-schema-test-suite/tests")
gtest_discover_tests(config_tests DISCOVERY_TIMEOUT 60)

# store_tests: the result store, written alongside in study/store/ (built when both exist).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/result_store_test.cc AND TARGET interlock_store)
  add_executable(store_tests result_store_test.cc)
  target_link_libraries(store_tests PRIVATE interlock_store GTest::gtest_main)
  gtest_discover_tests(store_tests DISCOVERY_TIMEOUT 60)
endif()

# Every shipped config, studies and suites alike, passes `interlock check`: the schema, the
# study rules and each virtual test's own parameter checks (a template that is not connected,
# an unknown parameter), so that no config in configs/ fails only when a user runs it.
file(GLOB shipped_configs CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/configs/*.json ${PROJECT_SOURCE_DIR}/configs/examples/*.json)
foreach(config IN LISTS shipped_configs)
  file(RELATIVE_PATH config_name ${PROJECT_SOURCE_DIR}/configs ${config})
  add_test(NAME shipped_config/${config_name} COMMAND interlock check ${config})
endforeach()
