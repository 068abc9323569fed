# study/lab/morphology/: UIAIA shape indices (angularity, flat and elongated ratio, surface texture)
# of clump templates from their rendered silhouettes, and template choice for measured targets.
add_library(interlock_morphology STATIC
  angularity.cc
  flat_elongated.cc
  morphology.cc
  outline.cc
  silhouette.cc
  surface_texture.cc
  template_match.cc
)
target_include_directories(interlock_morphology PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(interlock_morphology PUBLIC interlock_clumps fmt::fmt)
