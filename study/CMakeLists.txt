# study/: scenes, virtual lab tests, the study runner and the `interlock` command line.
# The version header names the git revision being built; it is regenerated at every build
# (cmake/write_version_header.cmake), not once at configure time, and rewritten only when the
# revision changes.
set(INTERLOCK_VERSION_HEADER ${PROJECT_BINARY_DIR}/generated/study/version.h)
add_custom_target(interlock_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/version.h.in -DOUTPUT=${INTERLOCK_VERSION_HEADER}
          -DPROJECT_VERSION=${PROJECT_VERSION}
          -P ${PROJECT_SOURCE_DIR}/cmake/write_version_header.cmake
  BYPRODUCTS ${INTERLOCK_VERSION_HEADER}
  COMMENT "Version header with the git revision"
  VERBATIM)
# The default study of `interlock demo` (a small gradation optimization), compiled in.
set(INTERLOCK_DEFAULT_STUDY_FILE ${PROJECT_SOURCE_DIR}/configs/optimize-demo.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${INTERLOCK_DEFAULT_STUDY_FILE})
file(READ ${INTERLOCK_DEFAULT_STUDY_FILE} INTERLOCK_DEFAULT_STUDY)
configure_file(cli/default_study_text.h.in
               ${PROJECT_BINARY_DIR}/generated/study/cli/default_study_text.h @ONLY)

# The rut-curve fits are plain numerics, shared with the reports (reports/fidelity_check.cc).
add_library(interlock_rut_fit STATIC cyclic/rut_fit.cc)
target_include_directories(interlock_rut_fit PUBLIC ${PROJECT_SOURCE_DIR})

add_library(interlock_study
  scenes/pour_periodic.cc
  scenes/settle_demo.cc
  metrics/solid_fraction.cc
  virtual_tests/virtual_test.cc
  virtual_tests/analytic_test.cc
  virtual_tests/geogrid_specimen.cc
  virtual_tests/rib_tensile_test.cc
  virtual_tests/flexural_test.cc
  virtual_tests/compression_test.cc
  virtual_tests/clump_scene.cc
  virtual_tests/repose_test.cc
  virtual_tests/cyclic_plate_options.cc
  virtual_tests/cyclic_plate_test.cc
  cyclic/layer_metrics.cc
  cyclic/compaction_monitor.cc
  cyclic/settled_porosity_match.cc
  cyclic/layer_specimen.cc
  cyclic/specimen_keys.cc
  cyclic/specimen_spec.cc
  cyclic/plate_load.cc
  cyclic/world_frame.cc
  design_methods/giroud_han.cc
  cyclic/specimen_file.cc
  metrics/heap_surface.cc
  runner/evaluator.cc
  runner/prerun_constraints.cc
  runner/progress.cc
  runner/study_design.cc
  runner/study_runner.cc
  runner/surrogate_stage.cc
  runner/task_runner.cc
  runner/mpi_session.cc
)
target_include_directories(interlock_study PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
add_dependencies(interlock_study interlock_version)
target_link_libraries(interlock_study PUBLIC interlock_engine interlock_config interlock_store
                      interlock_optimizers interlock_rut_fit fmt::fmt)
# Component libraries built from their own folders when present.
foreach(component interlock_geogrid interlock_clumps interlock_morphology interlock_gradation)
  if(TARGET ${component})
    target_link_libraries(interlock_study PUBLIC ${component})
  endif()
endforeach()
# MPI (OpenMPI from Debian) spreads a study's runs over ranks; without it the same program runs
# serially. scripts/setup-deps installs it.
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  target_compile_definitions(interlock_study PRIVATE INTERLOCK_HAVE_MPI)
  target_link_libraries(interlock_study PRIVATE MPI::MPI_CXX)
endif()

add_executable(interlock
  cli/main.cc
  cli/bench_command.cc
  cli/demo_command.cc
  cli/morphology_command.cc
  cli/study_commands.cc
  cli/stop_signals.cc
  cli/store_errors.cc
  cli/suite.cc
)
add_dependencies(interlock interlock_version)
target_link_libraries(interlock PRIVATE interlock_study interlock_reports CLI11::CLI11 fmt::fmt)
