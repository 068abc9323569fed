# tests/ mirrors the source tree: tests/engine/ for engine/, tests/study/ for study/ (config,
# store, lab, protocols, runner), tests/optimizers/, tests/reports/, tests/app/ for the
# executable, and tests/fuzz/ for the config fuzz target. Each folder owns its CMakeLists.txt.
find_package(GTest REQUIRED)
include(GoogleTest)
foreach(component engine study optimizers reports app fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt AND
     NOT component IN_LIST INTERLOCK_SKIP_COMPONENTS)
    add_subdirectory(${component})
  endif()
endforeach()

# The layout rules of DESIGN.md (folder include cycles, the lab's and the engine's boundaries,
# no *_test files among production code), checked on the source tree's #include lines; and the
# checker's own test, which builds small trees that break each rule.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layout_rules
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check-layout ${PROJECT_SOURCE_DIR})
add_test(NAME layout_rules_self_test
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check-layout --self-test)
# Every virtual-test option's default lives in its declaration alone (scripts/check-defaults
# reads the shipped test schemas and refuses a by-name fallback elsewhere), and the check's own
# test, which plants two fallbacks in a scratch tree.
add_test(NAME defaults_declared_once
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check-defaults
                 --root ${PROJECT_SOURCE_DIR})
add_test(NAME defaults_declared_once_self_test
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check-defaults --self-test)
# The user documentation against the binary: docs/tests/TEST.md shows what `interlock describe
# TEST` prints (a stale, missing or orphan page fails), with the generator's own test; and the
# commands README.md marks runnable, run as shown in a scratch copy of the tracked files.
add_test(NAME test_docs_up_to_date
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/generate-test-docs --check
                 --interlock $<TARGET_FILE:interlock> --docs ${PROJECT_SOURCE_DIR}/docs/tests)
add_test(NAME test_docs_self_test
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/generate-test-docs --self-test)
add_test(NAME readme_commands
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check-readme
                 --root ${PROJECT_SOURCE_DIR} --build ${PROJECT_BINARY_DIR})
add_test(NAME readme_commands_self_test
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check-readme --self-test)
