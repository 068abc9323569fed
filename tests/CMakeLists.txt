# tests/ mirrors the source tree: tests/engine/ for engine/, tests/study/ for study/ (config,
# store, lab, protocols, runner), tests/optimizers/, tests/reports/, tests/app/ for the
# executable, and tests/fuzz/ for the config fuzz target. Each folder owns its CMakeLists.txt.
find_package(GTest REQUIRED)
include(GoogleTest)
foreach(component engine study optimizers reports app fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt AND
     NOT component IN_LIST INTERLOCK_SKIP_COMPONENTS)
    add_subdirectory(${component})
  endif()
endforeach()
