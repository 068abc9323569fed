# The DEM engine: a library that knows nothing of geogrids or studies.
add_library(interlock_engine
  bodies.cc
  contact_properties.cc
  neighbor_search.cc
  snapshot.cc
  walls.cc
  world.cc
  world_lists.cc
  world_observers.cc
  world_step.cc
  world_contacts.cc
  world_bonds.cc
  world_bond_stage.cc
  world_clumps.cc
  clump_shape.cc
)
target_include_directories(interlock_engine PUBLIC ${PROJECT_SOURCE_DIR})
# Eigen: the inertia tensors of clump shapes and their principal axes.
find_package(Eigen3 REQUIRED NO_MODULE)
target_link_libraries(interlock_engine PUBLIC OpenMP::OpenMP_CXX fmt::fmt PRIVATE Eigen3::Eigen)
