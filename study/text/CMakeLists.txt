# study/text/: text helpers below every other study folder: "did you mean" suggestions
# (closest_name.h) and JSON values shortened for messages (json_text.h).
find_package(nlohmann_json REQUIRED)
add_library(interlock_text STATIC closest_name.cc json_text.cc)
target_include_directories(interlock_text PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(interlock_text PUBLIC nlohmann_json::nlohmann_json)
