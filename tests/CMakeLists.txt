# Tests: support (harness), host/sdk tests, and one folder per area.
add_library(peral_test_support STATIC support/harness.cpp)
add_library(peral::test_support ALIAS peral_test_support)
target_include_directories(peral_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(peral_test_support PUBLIC peral::host)
target_compile_definitions(peral_test_support PUBLIC PERAL_PLUGIN_DIR="${PERAL_PLUGIN_DIR}")
peral_warnings(peral_test_support)

foreach(dir host sim lidar_ingest livox_replay odometry mapping planner controller experiments metrics station soak fuzz recording interop security)
  if(NOT PERAL_AREAS STREQUAL "all" AND NOT dir IN_LIST PERAL_AREAS)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

add_subdirectory(packaging)
add_test(NAME cli.check_example_config COMMAND ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/peral check ${CMAKE_SOURCE_DIR}/config/examples/chatter.yaml)
# Bad config: exit code exactly 2 and a message naming the key and the suggestion.
add_test(NAME cli.bad_config_exits_2 COMMAND bash -c
  "out=$(\"$0\" run \"$1\" --set talker.rte=1 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 2 ] && echo \"$out\" | grep -q \"did you mean 'rate'\""
  ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/peral ${CMAKE_SOURCE_DIR}/config/examples/chatter.yaml)
peral_pin_tests_to_loopback()
