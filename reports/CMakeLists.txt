# reports/: tables (and later plots, exports) made from a result store alone.
add_library(interlock_reports tables.cc cyclic_table.cc)
target_include_directories(interlock_reports PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(interlock_reports PUBLIC interlock_store interlock_config fmt::fmt)
