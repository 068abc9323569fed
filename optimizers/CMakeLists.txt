# optimizers/: design spaces, designs of experiments, replicate statistics and the NLopt
# adapter. Sees only a callable objective and a design space: no engine/ or study/ here.
# Debian installs two NLopt CMake packages under the same name: nlopt (the C library) and
# nlopt_cxx (libnlopt-cxx-dev: the same built with NLopt's C++ algorithms, which GN_AGS needs).
# The hint prefers the second; nlopt.hpp works over either.
set(INTERLOCK_NLOPT_CXX_DIR /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
if(NOT TARGET NLopt::nlopt_cxx AND NOT TARGET NLopt::nlopt)
  # A build directory configured before may have cached the C-only package: prefer the C++ one.
  if(EXISTS ${INTERLOCK_NLOPT_CXX_DIR}/NLoptConfig.cmake)
    set(NLopt_DIR ${INTERLOCK_NLOPT_CXX_DIR} CACHE PATH "NLopt package (C++ build)" FORCE)
  endif()
  find_package(NLopt CONFIG REQUIRED HINTS ${INTERLOCK_NLOPT_CXX_DIR})
endif()
if(TARGET NLopt::nlopt_cxx)
  set(INTERLOCK_NLOPT_TARGET NLopt::nlopt_cxx)
else()
  set(INTERLOCK_NLOPT_TARGET NLopt::nlopt)
endif()

add_library(interlock_optimizers STATIC
  least_squares_uncertainty.cc
  design_space.cc
  doe.cc
  nlopt_search.cc
  gaussian_process.cc
  expected_improvement.cc
  acquisition_maximizer.cc
  surrogate_search.cc
  benchmark_functions.cc
)
target_include_directories(interlock_optimizers PUBLIC ${PROJECT_SOURCE_DIR})
# fmt is public: replicate_stats.h formats its messages inline. NLopt stays private: no
# public header includes nlopt.hpp.
# Eigen: the Gaussian process's Cholesky factorization (private: no public header includes it).
find_package(Eigen3 REQUIRED NO_MODULE)
target_link_libraries(interlock_optimizers PUBLIC fmt::fmt PRIVATE ${INTERLOCK_NLOPT_TARGET}
                      Eigen3::Eigen)
