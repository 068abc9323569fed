# app/: the `interlock` executable — its command line (CLI11) and one file per subcommand. It is
# the only folder that sees both the study layer and the reports.
#
# The default study of `interlock demo` (a small gradation optimization), compiled in.
set(INTERLOCK_DEFAULT_STUDY_FILE ${PROJECT_SOURCE_DIR}/configs/optimize-demo.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${INTERLOCK_DEFAULT_STUDY_FILE})
file(READ ${INTERLOCK_DEFAULT_STUDY_FILE} INTERLOCK_DEFAULT_STUDY)
configure_file(default_study_text.h.in
               ${PROJECT_BINARY_DIR}/generated/app/default_study_text.h @ONLY)

# A stored study's report tables: the store's config parsed (study/config) for reports/, which
# never parses a config itself. A library so that the report and runner tests use it too.
add_library(interlock_study_report STATIC study_report.cc)
target_include_directories(interlock_study_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(interlock_study_report PUBLIC interlock_config interlock_store interlock_reports)

add_executable(interlock
  main.cc
  bench_command.cc
  cache_command.cc
  demo_command.cc
  describe_command.cc
  morphology_command.cc
  study_commands.cc
  stop_signals.cc
  store_errors.cc
  suite.cc
)
target_include_directories(interlock PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
add_dependencies(interlock interlock_version)
target_link_libraries(interlock PRIVATE interlock_study interlock_study_report interlock_scenes interlock_reports
                      CLI11::CLI11 fmt::fmt)
