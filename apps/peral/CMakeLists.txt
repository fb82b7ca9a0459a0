# The `peral` CLI: host (run/check/components), DDS tools (topics/echo), benchmarks, and the
# sub-commands each area registers from its own cmd_*.cpp.
add_subdirectory(host)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/experiment/CMakeLists.txt AND (PERAL_AREAS STREQUAL "all" OR "experiments" IN_LIST PERAL_AREAS))
  add_subdirectory(experiment)
endif()

file(GLOB PERAL_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(peral main.cpp message_registry.cpp ${PERAL_CMD_SOURCES})
target_link_libraries(peral PRIVATE peral::host CLI11::CLI11)
set(PERAL_CLI_LIBS peral::sim_core peral::mapping_core peral::experiment_core peral::odometry_core
    peral::planner_core peral::controller_core peral::lidar_ingest_core peral::metrics_core)
foreach(lib ${PERAL_CLI_LIBS})
  if(TARGET ${lib})
    target_link_libraries(peral PRIVATE ${lib})
  endif()
endforeach()
target_compile_definitions(peral PRIVATE PERAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
peral_warnings(peral)
add_dependencies(peral peral_plugins)
