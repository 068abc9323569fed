# reports/: tables, plots and the HTML page made from a result store alone.
find_package(Eigen3 REQUIRED NO_MODULE)  # the local least-squares fit of the sensitivity
# Cairo (libcairo2-dev) draws the plots: SVG here, PNG and PDF from the same calls.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_library(interlock_reports
  tables.cc
  calibration_report.cc
  cyclic_table.cc
  fidelity_check.cc
  record_stats.cc
  optimization_report.cc
  surrogate_report.cc
  study_plots.cc
  html_report.cc
  html_table.cc
  markdown_html.cc
  extrapolation.cc
  headline.cc
  reference_designs.cc
  gradation_curves.cc
  cyclic_plots.cc
  plots/chart.cc
  plots/specimen_render.cc
)
target_include_directories(interlock_reports PUBLIC ${PROJECT_SOURCE_DIR})
# interlock_study: the registry makes the study's test by name for its metrics' units.
target_link_libraries(interlock_reports PUBLIC interlock_optimizers interlock_store interlock_config interlock_lab_metrics
                      interlock_study interlock_geogrid fmt::fmt
                      PRIVATE Eigen3::Eigen PkgConfig::CAIRO)
