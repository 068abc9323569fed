# study/lab/gradation/: aggregate gradations (Peralta's binary mixtures, sieve tables), particle
# diameters sampled from them, random loose packings of spheres for lifts, and an analytic
# binary packing model. Depends only on header-only parts of the engine (vec3.h, error.h).
add_library(interlock_gradation STATIC
  binary_mixture.cc
  binary_packing_model.cc
  packing.cc
  sieve_gradation.cc
)
target_include_directories(interlock_gradation PUBLIC ${PROJECT_SOURCE_DIR})
