# LiDAR-inertial odometry: pure core (Eigen only) + the component glue.
add_library(peral_odometry_core STATIC
  core/src/imu_initializer.cpp
  core/src/imu_propagator.cpp
  core/src/deskew.cpp
  core/src/voxel_map.cpp
  core/src/voxel_downsample.cpp
  core/src/point_to_plane.cpp
  core/src/scan_registration.cpp
  core/src/stamp_monitor.cpp
  core/src/frame_sync.cpp
  core/src/degeneracy.cpp
  core/src/lidar_inertial_odometry.cpp)
add_library(peral::odometry_core ALIAS peral_odometry_core)
target_include_directories(peral_odometry_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_link_libraries(peral_odometry_core PUBLIC Eigen3::Eigen)
peral_warnings(peral_odometry_core)

peral_component(TYPE odometry SOURCES odometry_component.cpp LIBS peral::odometry_core)
