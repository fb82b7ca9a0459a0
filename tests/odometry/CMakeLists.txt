add_library(peral_odometry_testdata STATIC synthetic_world.cpp)
target_link_libraries(peral_odometry_testdata PUBLIC peral::odometry_core)
target_include_directories(peral_odometry_testdata PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
peral_warnings(peral_odometry_testdata)

peral_test(test_odometry_core
  SOURCES test_propagation.cpp test_deskew.cpp test_scan_pair.cpp test_voxel_map.cpp test_lio_synthetic.cpp
  LIBS peral_odometry_testdata)

if(TARGET peral::test_support)
  peral_test(test_odometry_component
    SOURCES test_odometry_component.cpp
    LIBS peral::test_support peral_odometry_testdata)
endif()
