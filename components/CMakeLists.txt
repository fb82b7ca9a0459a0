# One folder per component; sdk/ is the kit every component links.
add_custom_target(peral_plugins)
add_subdirectory(sdk)
foreach(dir examples sim lidar_ingest odometry mapping planner controller)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
