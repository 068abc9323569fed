# study/: scenes, virtual lab tests, the study runner and the `interlock` command line.
configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/study/version.h @ONLY)

add_library(interlock_study
  scenes/pour_periodic.cc
  scenes/settle_demo.cc
  metrics/solid_fraction.cc
)
target_include_directories(interlock_study PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(interlock_study PUBLIC interlock_engine fmt::fmt)

add_executable(interlock
  cli/main.cc
  cli/bench_command.cc
  cli/demo_command.cc
)
target_link_libraries(interlock PRIVATE interlock_study CLI11::CLI11 fmt::fmt)
