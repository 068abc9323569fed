# tests/fuzz/: the config fuzz target (config_fuzz.cc): every shipped config, mutated, through the
# real `interlock check` and `interlock run`. A bounded minute in the default suite; ten minutes
# under the "long" label (scripts/test --long).
add_executable(config_fuzz config_fuzz.cc)
find_package(nlohmann_json REQUIRED)
target_link_libraries(config_fuzz PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(config_fuzz interlock)
add_test(NAME config_fuzz
         COMMAND config_fuzz --interlock $<TARGET_FILE:interlock>
                 --configs ${PROJECT_SOURCE_DIR}/configs --seconds 60 --seed 1)
set_tests_properties(config_fuzz PROPERTIES TIMEOUT 300)
add_test(NAME config_fuzz_long
         COMMAND config_fuzz --interlock $<TARGET_FILE:interlock>
                 --configs ${PROJECT_SOURCE_DIR}/configs --seconds 600 --seed 2)
set_tests_properties(config_fuzz_long PROPERTIES LABELS long TIMEOUT 1200)
