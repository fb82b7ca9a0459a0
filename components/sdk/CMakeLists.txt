# The kit every component links: Component/Context contract, message traits, cloud view.
add_library(peral_sdk SHARED src/pointcloud.cpp src/qos.cpp src/param_range.cpp)
add_library(peral::sdk ALIAS peral_sdk)
target_include_directories(peral_sdk PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(peral_sdk PROPERTIES EXPORT_NAME sdk)
target_link_libraries(peral_sdk PUBLIC peral::msgs Eigen3::Eigen yaml-cpp spdlog::spdlog)
peral_warnings(peral_sdk)

# DDS-free helpers shared by algorithm cores: atomic file writes, the one PCD reader/writer (with
# its LZF codec), the OctoMap byte-stream check, number formatting, the one process spawner.
add_library(peral_util STATIC util/src/atomic_file.cpp util/src/lzf.cpp util/src/pcd.cpp util/src/octree_bytes.cpp
  util/src/number_format.cpp util/src/process.cpp)
add_library(peral::util ALIAS peral_util)
target_include_directories(peral_util PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/util/include> $<INSTALL_INTERFACE:include>)
set_target_properties(peral_util PROPERTIES EXPORT_NAME util)
target_link_libraries(peral_util PUBLIC Eigen3::Eigen)
peral_warnings(peral_util)
# The one PNG encoder (libpng), apart so that util's users do not all link libpng.
if(TARGET PNG::PNG)
  add_library(peral_png STATIC util/src/png.cpp)
  add_library(peral::png ALIAS peral_png)
  target_link_libraries(peral_png PUBLIC peral::util PRIVATE PNG::PNG)
  peral_warnings(peral_png)
endif()
