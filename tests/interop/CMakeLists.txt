# Interoperability with standard DDS tools and the remote station, over real interfaces in
# network namespaces the tests create and remove (skipped with a message where not permitted):
#   interop.cyclone_reads_odom_default_settings  an independent Cyclone DDS client (types from
#       idl/ by Cyclone's own idlc) receives rt/odom from a host with default DDS settings
#   interop.remote_station_over_veth              robot and `peral station` in two namespaces
#       joined by a veth pair: telemetry and the browser view's HTTP cross a real interface
set(netns ${CMAKE_CURRENT_SOURCE_DIR}/netns_test.sh)
if(CycloneDDS_FOUND)
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/cyclone_types)
  file(MAKE_DIRECTORY ${gen})
  set(gen_c)
  foreach(idl builtin_interfaces std_msgs geometry_msgs nav_msgs)
    add_custom_command(
      OUTPUT ${gen}/${idl}.c ${gen}/${idl}.h
      COMMAND idlc -Wno-implicit-extensibility -I ${CMAKE_SOURCE_DIR}/idl -o ${gen} ${CMAKE_SOURCE_DIR}/idl/${idl}.idl
      DEPENDS ${CMAKE_SOURCE_DIR}/idl/${idl}.idl
      COMMENT "Cyclone idlc ${idl}.idl"
      VERBATIM)
    list(APPEND gen_c ${gen}/${idl}.c)
  endforeach()
  set_source_files_properties(${gen_c} PROPERTIES COMPILE_OPTIONS "-w")
  add_executable(peral_cyclone_echo cyclone_echo.c ${gen_c})
  target_include_directories(peral_cyclone_echo PRIVATE ${gen})
  target_link_libraries(peral_cyclone_echo PRIVATE CycloneDDS::ddsc)
  target_compile_options(peral_cyclone_echo PRIVATE -Wall -Wextra -Werror)
  set(cyclone $<TARGET_FILE:peral_cyclone_echo>)
else()
  message(STATUS "interop: Cyclone DDS not found (cyclonedds-dev, cyclonedds-tools): its test will skip")
  set(cyclone "")
endif()
add_test(NAME interop.cyclone_reads_odom_default_settings
         COMMAND bash ${netns} interop ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/peral "${cyclone}")
add_test(NAME interop.remote_station_over_veth
         COMMAND bash ${netns} remote ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/peral "")
set_tests_properties(interop.cyclone_reads_odom_default_settings interop.remote_station_over_veth PROPERTIES
                     SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 300
                     ENVIRONMENT "PERAL_PLUGIN_PATH=${PERAL_PLUGIN_DIR}")
peral_pin_tests_to_loopback()
