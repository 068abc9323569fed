# study/lab/clumps/: clump templates (rigid sets of overlapping pebbles), the thesis's built-ins and
# user templates from JSON. Geometry only: it needs no engine, so the morphology tools and
# their tests build without one.
add_library(interlock_clumps STATIC
  builtin_templates.cc
  clump_template.cc
  template_json.cc
  clump_scene.cc
)
target_include_directories(interlock_clumps PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(interlock_clumps PUBLIC interlock_engine interlock_text fmt::fmt)
