# tests/reports/: the plots, the HTML page (loaded in headless Chromium when it is installed)
# and their helpers.
add_executable(report_tests
  chart_test.cc
  cyclic_table_test.cc
  fidelity_check_test.cc
  html_report_test.cc
  frame_file_test.cc
  study_plots_test.cc
  summary_table_test.cc
)
target_link_libraries(report_tests PRIVATE interlock_study interlock_study_report GTest::gtest_main)
gtest_discover_tests(report_tests DISCOVERY_TIMEOUT 60)
