# engine/scenes/: small scenes built on the engine's public headers alone (a periodic pour, a
# settling demo), shared by the engine's tests and `interlock bench`. Not part of the engine.
add_library(interlock_scenes STATIC pour_periodic.cc settle_demo.cc)
target_include_directories(interlock_scenes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(interlock_scenes PUBLIC interlock_engine)
