# study/lab/design_methods/: continuum design methods the DEM answer is compared with
# (Giroud & Han 2004 for unpaved roads).
add_library(interlock_design_methods STATIC giroud_han.cc)
target_include_directories(interlock_design_methods PUBLIC ${PROJECT_SOURCE_DIR})
