# study/lab/geogrid/: triaxial geogrid products, their micromechanical parameters (thesis §4.4.2)
# and the bonded-sphere geometry of sheets and lab specimens (thesis §4.4.5).
add_library(interlock_geogrid STATIC
  product_table.cc
  micromechanics.cc
  lattice.cc
  tx_geogrid.cc
  tx_patches.cc
  install_geogrid.cc
)
target_include_directories(interlock_geogrid PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(interlock_geogrid PUBLIC interlock_engine interlock_text)
