# study/: the study machinery (config, store, runner, the virtual-test interface), the physical
# lab (lab/: geogrids, gradations, clumps, morphology, metrics, design methods) and the virtual
# test protocols (protocols/: one folder per test). The lab folders and study/text, config and
# store build their own libraries (top-level CMakeLists.txt); this file builds the protocols and
# the runner into interlock_study.
#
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

# interlock_virtual_test: the VirtualTest interface and the typed-options framework
# (virtual_test/option_set.h), which the protocols, describe and the runner build on.
add_library(interlock_virtual_test STATIC virtual_test/option_set.cc)
target_include_directories(interlock_virtual_test PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(interlock_virtual_test PUBLIC interlock_engine interlock_config
                      interlock_store interlock_text)

add_library(interlock_study
  protocols/registry.cc
  protocols/shared/geogrid_specimen.cc
  protocols/analytic/analytic.cc
  protocols/rib_tensile/rib_tensile.cc
  protocols/flexural/flexural.cc
  protocols/compression/compression.cc
  protocols/repose/repose.cc
  protocols/cyclic_plate/cyclic_plate.cc
  protocols/cyclic_plate/cyclic_plate_options.cc
  protocols/cyclic_plate/layer_metrics.cc
  protocols/cyclic_plate/compaction_monitor.cc
  protocols/cyclic_plate/settled_porosity_match.cc
  protocols/cyclic_plate/layer_specimen.cc
  protocols/cyclic_plate/specimen_keys.cc
  protocols/cyclic_plate/specimen_spec.cc
  protocols/cyclic_plate/plate_load.cc
  protocols/cyclic_plate/force_pulse.cc
  protocols/cyclic_plate/world_frame.cc
  protocols/cyclic_plate/specimen_file.cc
  runner/design_space_check.cc
  runner/evaluator.cc
  runner/multi_target_calibration.cc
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
target_link_libraries(interlock_study PUBLIC interlock_virtual_test interlock_engine
                      interlock_config interlock_store interlock_optimizers interlock_lab_metrics
                      interlock_design_methods fmt::fmt)
# Lab libraries built from their own folders when present.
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
