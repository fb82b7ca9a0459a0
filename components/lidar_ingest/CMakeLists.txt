# LiDAR ingestion: frame cleaning core, Livox Mid-360 UDP packet parsing, and two components:
# lidar_ingest (lidar/raw -> lidar/points) and mid360 (UDP driver -> lidar/raw + imu).
add_library(peral_lidar_ingest_core STATIC
  core/src/cloud_filter.cpp
  core/src/mount_derotator.cpp
  core/src/livox_packet.cpp
  core/src/livox_frame_assembler.cpp
  core/src/packet_sequence.cpp
  core/src/source_lock.cpp)
add_library(peral::lidar_ingest_core ALIAS peral_lidar_ingest_core)
target_include_directories(peral_lidar_ingest_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
peral_warnings(peral_lidar_ingest_core)
# The adapters' side: the UDP socket the mid360 driver (and livox_replay) use.
add_library(peral_lidar_ingest_io STATIC io/src/udp_socket.cpp)
add_library(peral::lidar_ingest_io ALIAS peral_lidar_ingest_io)
target_include_directories(peral_lidar_ingest_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io/include)
peral_warnings(peral_lidar_ingest_io)

peral_component(TYPE lidar_ingest SOURCES lidar_ingest_component.cpp LIBS peral::lidar_ingest_core)
peral_component(TYPE mid360 SOURCES mid360_component.cpp LIBS peral::lidar_ingest_core peral::lidar_ingest_io)
