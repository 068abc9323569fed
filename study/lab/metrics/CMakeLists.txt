# study/lab/metrics/: what is measured on a specimen — solid fraction, a heap's surface and
# slope, the rut curve's fits and shakedown range — plain numerics over engine state, shared
# with the reports.
add_library(interlock_lab_metrics STATIC solid_fraction.cc heap_surface.cc rut_fit.cc
            shakedown.cc)
target_include_directories(interlock_lab_metrics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(interlock_lab_metrics PUBLIC interlock_engine)
