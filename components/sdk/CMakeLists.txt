# The kit every component links: Component/Context contract, message traits, cloud view.
add_library(peral_sdk SHARED src/pointcloud.cpp src/qos.cpp)
add_library(peral::sdk ALIAS peral_sdk)
target_include_directories(peral_sdk PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(peral_sdk PUBLIC peral::msgs Eigen3::Eigen yaml-cpp spdlog::spdlog)
peral_warnings(peral_sdk)

# DDS-free helpers shared by algorithm cores (atomic file writes).
add_library(peral_util STATIC util/src/atomic_file.cpp)
add_library(peral::util ALIAS peral_util)
target_include_directories(peral_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/util/include)
peral_warnings(peral_util)
