# tests/reports/: the plots, the HTML page (loaded in headless Chromium when it is installed)
# and their helpers.
add_executable(report_tests
  calibration_report_test.cc
  chart_test.cc
  csv_tables_test.cc
  cyclic_plots_test.cc
  cyclic_table_test.cc
  fidelity_check_test.cc
  gradation_curves_test.cc
  headline_test.cc
  html_table_test.cc
  html_report_test.cc
  frame_file_test.cc
  study_plots_test.cc
  summary_table_test.cc
  surrogate_report_test.cc
)
target_link_libraries(report_tests PRIVATE interlock_study interlock_study_report GTest::gtest_main)
# The stores of earlier layouts the store tests keep (tests/study/store/data/*/README.md).
target_compile_definitions(report_tests PRIVATE
                           INTERLOCK_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/study/store/data")
gtest_discover_tests(report_tests DISCOVERY_TIMEOUT 60)

# scripts/read-results-example.py: quoted verbatim by docs/results-layout.md, and run on the
# store of a real (analytic) study; skipped where h5py or pandas is missing (CI may lack them).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME results_layout_doc_quotes_example
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/read_results_example_test.py
                 doc ${PROJECT_SOURCE_DIR})
add_test(NAME read_results_example
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/read_results_example_test.py
                 run ${PROJECT_SOURCE_DIR} $<TARGET_FILE:interlock>
                 ${CMAKE_CURRENT_BINARY_DIR}/read-results-example-study)
set_tests_properties(read_results_example PROPERTIES SKIP_RETURN_CODE 77)
