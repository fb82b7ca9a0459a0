peral_test(test_lidar_ingest_core
  SOURCES test_cloud_filter.cpp test_livox_packet.cpp test_mount_derotator.cpp
  LIBS peral::lidar_ingest_core peral::lidar_ingest_io Eigen3::Eigen)
if(TARGET peral::test_support)
  peral_test(test_lidar_ingest_component
    SOURCES test_ingest_component.cpp
    LIBS peral::test_support peral::lidar_ingest_core peral::lidar_ingest_io)
endif()
peral_benchmark(bench_lidar_ingest SOURCES bench_lidar_ingest.cpp LIBS peral::lidar_ingest_core)
