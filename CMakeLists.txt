cmake_minimum_required(VERSION 3.25)
project(Interlock VERSION 0.1.0 LANGUAGES CXX)

# Release by default: DEM runs are useless in Debug except for debugging.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(INTERLOCK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(INTERLOCK_NATIVE "Tune for the build machine's CPU (-march=native)" OFF)
option(INTERLOCK_BUILD_TESTS "Build the GoogleTest suite" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
endif()
# sqrt without the errno branch; no fused multiply-add contraction, so that results do not
# depend on the instruction set (-march) the binary was built for. IEEE semantics are kept.
add_compile_options(-fno-math-errno -ffp-contract=off)
if(INTERLOCK_NATIVE)
  add_compile_options(-march=native)
endif()
if(INTERLOCK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenMP REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

add_subdirectory(engine)
add_subdirectory(engine/scenes)
# Component folders each own their CMakeLists.txt (one target per folder).
# INTERLOCK_SKIP_COMPONENTS (a list, e.g. "study/lab/morphology") leaves folders out of a
# developer build while they are being worked on.
set(INTERLOCK_SKIP_COMPONENTS "" CACHE STRING "Component folders to leave out of the build")
foreach(component study/text study/config study/store study/lab/geogrid study/lab/clumps
                  study/lab/morphology study/lab/gradation study/lab/metrics study/lab/design_methods
                  optimizers reports)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${component}/CMakeLists.txt AND
     NOT component IN_LIST INTERLOCK_SKIP_COMPONENTS)
    add_subdirectory(${component})
  endif()
endforeach()
add_subdirectory(study)
add_subdirectory(app)

if(INTERLOCK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
