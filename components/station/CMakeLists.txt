# Ground station: follows a robot over DDS; browser view (HTTP + server-sent events, assets
# embedded from web/), log lines, latest map on disk, optional teleop.

file(GLOB PERAL_WEB_FILES ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PERAL_WEB_FILES})
set(assets "")
foreach(f ${PERAL_WEB_FILES})
  get_filename_component(n ${f} NAME)
  get_filename_component(ext ${f} LAST_EXT)
  set(type "text/plain; charset=utf-8")
  if(ext STREQUAL ".html")
    set(type "text/html; charset=utf-8")
  elseif(ext STREQUAL ".js")
    set(type "text/javascript; charset=utf-8")
  elseif(ext STREQUAL ".css")
    set(type "text/css; charset=utf-8")
  endif()
  file(READ ${f} text)
  string(APPEND assets "    {\"/${n}\", \"${type}\", R\"peral_web(${text})peral_web\"},\n")
endforeach()
set(PERAL_WEB_ASSETS "${assets}")
configure_file(core/src/web_assets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp @ONLY)

add_library(peral_station_core STATIC
  core/src/http_request.cpp
  core/src/http_server.cpp
  core/src/station_state.cpp
  core/src/top_down_map.cpp
  core/src/voxel_preview.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
add_library(peral::station_core ALIAS peral_station_core)
target_include_directories(peral_station_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_include_directories(peral_station_core SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(peral_station_core PUBLIC ${OCTOMAP_LIBRARIES} PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
peral_warnings(peral_station_core)

peral_component(TYPE station SOURCES station_component.cpp LIBS peral::station_core peral::util)
peral_component(TYPE cloud_preview SOURCES cloud_preview_component.cpp LIBS peral::station_core)
peral_component(TYPE timing_probe SOURCES timing_probe_component.cpp LIBS peral::util)
