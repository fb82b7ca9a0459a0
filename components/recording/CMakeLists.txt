# Recording: an MCAP writer/reader written from the published specification (core, no DDS),
# ros2msg schemas derived from idl/, and the recorder / player components behind
# `peral record` and `peral play`.
set(idl_dir ${CMAKE_SOURCE_DIR}/idl)
file(GLOB PERAL_IDL_FILES ${idl_dir}/*.idl)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PERAL_IDL_FILES})
set(embedded "")
foreach(f ${PERAL_IDL_FILES})
  get_filename_component(n ${f} NAME)
  file(READ ${f} text)
  string(APPEND embedded "    {\"${n}\", R\"peral_idl(${text})peral_idl\"},\n")
endforeach()
set(PERAL_EMBEDDED_IDL "${embedded}")
configure_file(core/src/builtin_idl.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_idl.cpp @ONLY)

add_library(peral_recording_core STATIC
  core/src/crc32.cpp
  core/src/mcap_writer.cpp
  core/src/mcap_reader.cpp
  core/src/ros2msg.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_idl.cpp)
add_library(peral::recording_core ALIAS peral_recording_core)
target_include_directories(peral_recording_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
peral_warnings(peral_recording_core)
# GCC 12 at -O3 reports byte-vector growth from an empty vector as an overflow and short string
# concatenation/replace as overlapping memcpy (known false positives of -Wstringop-overflow,
# -Wstringop-overread and -Wrestrict in GCC 12's libstdc++ inlining).
set(PERAL_GCC12_FALSE_POSITIVES -Wno-stringop-overflow -Wno-stringop-overread -Wno-restrict)
target_compile_options(peral_recording_core PRIVATE ${PERAL_GCC12_FALSE_POSITIVES})

# DDS-aware part: CDR (de)serialization and typed pub/sub of every PERAL type.
add_library(peral_recording STATIC src/recordable_types.cpp src/topic_writer.cpp src/topic_reader.cpp)
add_library(peral::recording ALIAS peral_recording)
target_include_directories(peral_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(peral_recording PUBLIC peral::sdk peral::recording_core)
peral_warnings(peral_recording)
target_compile_options(peral_recording PRIVATE ${PERAL_GCC12_FALSE_POSITIVES})

peral_component(TYPE recorder SOURCES recorder_component.cpp LIBS peral::recording)
peral_component(TYPE player SOURCES player_component.cpp LIBS peral::recording)
