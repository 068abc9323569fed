# study/store: the study's result store (results.journal + results.h5).
# FindHDF5 probes its C wrapper with the C compiler; the project itself is C++ only.
enable_language(C)
find_package(HDF5 REQUIRED COMPONENTS C)
# Header-only; the store compares configs by their parsed content (config_identity.h).
find_package(nlohmann_json REQUIRED)

add_library(interlock_store STATIC
  config_identity.cc
  crc32.cc
  evaluation_cache.cc
  evaluation_record.cc
  file_io.cc
  hdf5_util.cc
  journal.cc
  record_codec.cc
  result_store.cc
  sha256.cc
  frame_file.cc
  store_contents.cc
  store_file_reader.cc
  store_file_writer.cc
  store_seal.cc
  store_write_lock.cc
)
target_include_directories(interlock_store PUBLIC ${PROJECT_SOURCE_DIR})
# Public: the tests write foreign HDF5 files to check that the store refuses them.
target_include_directories(interlock_store SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_compile_definitions(interlock_store PUBLIC ${HDF5_DEFINITIONS})
target_link_libraries(interlock_store PUBLIC ${HDF5_C_LIBRARIES} PRIVATE nlohmann_json::nlohmann_json)
