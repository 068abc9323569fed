# study/config/: study documents -> typed specs (JSON loading, schema validation, semantics).

# The schema is compiled into the binary so that `interlock` never reads the source tree at run
# time; re-configure whenever the schema changes.
set(INTERLOCK_STUDY_SCHEMA_FILE ${PROJECT_SOURCE_DIR}/configs/schema/study.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${INTERLOCK_STUDY_SCHEMA_FILE})
file(READ ${INTERLOCK_STUDY_SCHEMA_FILE} INTERLOCK_STUDY_SCHEMA)
string(FIND "${INTERLOCK_STUDY_SCHEMA}" ")interlock_schema" delimiter_position)
if(NOT delimiter_position EQUAL -1)
  message(FATAL_ERROR "study.schema.json contains the raw-string delimiter )interlock_schema\"")
endif()
configure_file(study_schema_text.h.in
               ${PROJECT_BINARY_DIR}/generated/study/config/study_schema_text.h @ONLY)

find_package(nlohmann_json REQUIRED)

add_library(interlock_config STATIC
  calibration_targets.cc
  config_error.cc
  config_file.cc
  json_limits.cc
  schema_validator.cc
  study_parser.cc
  study_spec.cc
)
target_include_directories(interlock_config PUBLIC ${PROJECT_SOURCE_DIR}
                           PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(interlock_config PUBLIC nlohmann_json::nlohmann_json interlock_text)
