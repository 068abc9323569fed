# tests/study/: the study tree's tests, in the folders of what they test (config/, store/, lab/,
# protocols/, runner/). GTest and GoogleTest come from tests/CMakeLists.txt.

# config_tests: JSON loading, the schema validator, the study schema and its semantic rules,
# and the shipped example configs.
add_executable(config_tests
  config/config_file_test.cc
  config/config_schema_validator_test.cc
  config/config_schema_suite_test.cc
  config/config_study_parser_test.cc
  config/calibration_targets_test.cc
  config/config_examples_test.cc
  config/json_limits_test.cc
)
target_link_libraries(config_tests PRIVATE interlock_config GTest::gtest_main)
# Tests read the shipped examples from the source tree; the official JSON Schema test suite is
# a Debian package (json-schema-test-suite) and its test skips itself when it is absent.
target_compile_definitions(config_tests PRIVATE
  INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  INTERLOCK_JSON_SCHEMA_SUITE_DIR="/usr/share/json-schema-test-suite/tests")
gtest_discover_tests(config_tests DISCOVERY_TIMEOUT 60)

# store_tests: the result store (study/store/).
add_executable(store_tests store/result_store_test.cc store/record_codec_test.cc
               store/evaluation_cache_test.cc store/summary_table_test.cc)
target_link_libraries(store_tests PRIVATE interlock_store GTest::gtest_main)
# Stores written by earlier layouts (store/data/*/README.md says which), read by the tests.
target_compile_definitions(store_tests PRIVATE
                           INTERLOCK_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/store/data")
gtest_discover_tests(store_tests DISCOVERY_TIMEOUT 60)

# Every shipped config, studies and suites alike, passes `interlock check`: the schema, the
# study rules and each virtual test's own parameter checks (a template that is not connected,
# an unknown parameter), so that no config in configs/ fails only when a user runs it.
file(GLOB shipped_configs CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/configs/*.json ${PROJECT_SOURCE_DIR}/configs/examples/*.json)
foreach(config IN LISTS shipped_configs)
  file(RELATIVE_PATH config_name ${PROJECT_SOURCE_DIR}/configs ${config})
  add_test(NAME shipped_config/${config_name} COMMAND interlock check ${config})
endforeach()

# --- The physical lab (study/lab/) ---
# geogrid_tests: products, micromechanics and geometry of study/lab/geogrid/.
add_executable(geogrid_tests
  lab/geogrid/product_table_test.cc
  lab/geogrid/micromechanics_test.cc
  lab/geogrid/tx_geogrid_test.cc
  lab/geogrid/tx_patches_test.cc
  lab/geogrid/install_geogrid_test.cc
)
target_link_libraries(geogrid_tests PRIVATE interlock_geogrid GTest::gtest_main)
gtest_discover_tests(geogrid_tests DISCOVERY_TIMEOUT 60)

# morphology_tests: clump templates (study/lab/clumps/) and their shape indices
# (study/lab/morphology/). A few seconds: silhouettes are rendered at 200-400 pixels.
add_executable(morphology_tests
  lab/clumps/clump_template_test.cc
  lab/clumps/template_json_test.cc
  lab/morphology/outline_test.cc
  lab/morphology/angularity_test.cc
  lab/morphology/morphology_test.cc
  lab/morphology/template_match_test.cc
)
target_link_libraries(morphology_tests PRIVATE interlock_morphology GTest::gtest_main)
# template_json_test.cc reads the templates of docs/studies/repose/repose-round-unit-*/config.json.
target_compile_definitions(morphology_tests PRIVATE INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(morphology_tests DISCOVERY_TIMEOUT 60)

# gradation_tests: binary mixtures against Peralta (2016) §5.2-5.3, sieve tables and sampling,
# random loose packing, the binary packing model. A few seconds.
add_executable(gradation_tests
  lab/gradation/binary_mixture_test.cc
  lab/gradation/binary_packing_model_test.cc
  lab/gradation/packing_test.cc
  lab/gradation/sieve_gradation_test.cc
)
target_link_libraries(gradation_tests PRIVATE interlock_gradation GTest::gtest_main)
gtest_discover_tests(gradation_tests DISCOVERY_TIMEOUT 60)

# lab_method_tests: the rut-curve fits and shakedown range (study/lab/metrics/) and the Giroud &
# Han method (study/lab/design_methods/).
add_executable(lab_method_tests
  lab/metrics/rut_fit_test.cc
  lab/metrics/shakedown_test.cc
  lab/design_methods/giroud_han_test.cc
)
target_link_libraries(lab_method_tests PRIVATE interlock_lab_metrics interlock_design_methods
                      GTest::gtest_main)
gtest_discover_tests(lab_method_tests DISCOVERY_TIMEOUT 60)

# --- The virtual test interface (study/virtual_test/) ---
# virtual_test_tests: the typed-options framework (option_set.h, typed_virtual_test.h).
add_executable(virtual_test_tests virtual_test/option_set_test.cc)
target_link_libraries(virtual_test_tests PRIVATE interlock_virtual_test GTest::gtest_main)
gtest_discover_tests(virtual_test_tests DISCOVERY_TIMEOUT 60)

# --- The virtual test protocols (study/protocols/) ---
# analytic_tests: the analytic test's options (study/protocols/analytic/), milliseconds.
add_executable(analytic_tests protocols/analytic/analytic_test.cc)
target_link_libraries(analytic_tests PRIVATE interlock_study GTest::gtest_main)
gtest_discover_tests(analytic_tests DISCOVERY_TIMEOUT 60)

# cyclic_tests: the cyclic plate test's parts — layer measurements, parameter checks (seconds) —
# and, under the `long` label, a whole small specimen prepared and loaded.
add_executable(cyclic_tests
  protocols/cyclic_plate/compaction_monitor_test.cc
  protocols/cyclic_plate/settled_porosity_match_test.cc
  protocols/cyclic_plate/layer_metrics_test.cc
  protocols/cyclic_plate/cyclic_plate_check_test.cc
  protocols/cyclic_plate/cyclic_plate_estimate_test.cc
  protocols/cyclic_plate/specimen_keys_test.cc
  protocols/cyclic_plate/cyclic_validity_test.cc
  protocols/cyclic_plate/cyclic_plate_options_test.cc
  protocols/cyclic_plate/force_pulse_test.cc
)
target_link_libraries(cyclic_tests PRIVATE interlock_study GTest::gtest_main)
target_compile_definitions(cyclic_tests PRIVATE INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(cyclic_tests DISCOVERY_TIMEOUT 60)

add_executable(cyclic_long_tests protocols/cyclic_plate/cyclic_plate_run_test.cc)
target_link_libraries(cyclic_long_tests PRIVATE interlock_study GTest::gtest_main)
add_test(NAME cyclic_long_tests COMMAND cyclic_long_tests)
set_tests_properties(cyclic_long_tests PROPERTIES LABELS long TIMEOUT 3600)

# rib_tensile_tests: the rib tensile protocol and the shipped calibration studies (real DEM,
# NLopt, HDF5).
add_executable(rib_tensile_tests
  protocols/rib_tensile/rib_tensile_test.cc
  protocols/rib_tensile/rib_validity_test.cc
)
target_link_libraries(rib_tensile_tests PRIVATE interlock_study GTest::gtest_main)
target_compile_definitions(rib_tensile_tests PRIVATE INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(rib_tensile_tests DISCOVERY_TIMEOUT 60)

# geogrid_lab_tests: the geogrid options they share (study/protocols/shared/) and the geogrid
# lab protocols of thesis §4.4.4 (study/protocols/flexural/,
# study/protocols/compression/).
add_executable(geogrid_lab_tests protocols/geogrid_lab_test.cc protocols/lab_validity_test.cc
               protocols/shared/geogrid_specimen_test.cc)
target_link_libraries(geogrid_lab_tests PRIVATE interlock_study GTest::gtest_main)
gtest_discover_tests(geogrid_lab_tests DISCOVERY_TIMEOUT 60)

# repose_tests: the angle-of-repose protocol (study/protocols/repose/), its heap surface fit and
# clump scene helpers; small DEM heaps, about half a minute in all.
add_executable(repose_tests protocols/repose/repose_test.cc protocols/repose/repose_validity_test.cc)
target_link_libraries(repose_tests PRIVATE interlock_study GTest::gtest_main)
target_compile_definitions(repose_tests PRIVATE INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(repose_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# --- The study runner (study/runner/) ---
# runner_tests: configs, search, store and reports through the runner's API.
add_executable(runner_tests
  runner/study_runner_test.cc
  runner/multi_target_calibration_test.cc
  runner/optimize_stages_test.cc
  runner/surrogate_study_test.cc
  runner/surrogate_confirm_test.cc
  runner/resolved_options_test.cc
)
target_link_libraries(runner_tests PRIVATE interlock_study interlock_study_report GTest::gtest_main)
# surrogate_study_test.cc also runs a study through the executable (resume after kill -9).
target_compile_definitions(runner_tests PRIVATE INTERLOCK_CLI="$<TARGET_FILE:interlock>"
                           INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(runner_tests interlock)
gtest_discover_tests(runner_tests DISCOVERY_TIMEOUT 60)
