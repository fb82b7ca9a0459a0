add_library(peral_odometry_testdata STATIC synthetic_world.cpp lio_fault_run.cpp)
target_link_libraries(peral_odometry_testdata PUBLIC peral::odometry_core)
target_include_directories(peral_odometry_testdata PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
peral_warnings(peral_odometry_testdata)

peral_test(test_odometry_core
  SOURCES test_propagation.cpp test_deskew.cpp test_scan_pair.cpp test_voxel_map.cpp test_lio_synthetic.cpp
    test_lio_faults.cpp test_frame_sync.cpp
  LIBS peral_odometry_testdata peral::util)

if(TARGET peral::test_support)
  peral_test(test_odometry_component
    SOURCES test_odometry_component.cpp
    LIBS peral::test_support peral_odometry_testdata)
endif()

# Closed tests on simulator recordings (MCAP, recorded once into <build>/odometry_recordings).
if(TARGET peral::sim_core AND TARGET peral::recording)
  add_library(peral_odometry_simrec STATIC sim_run.cpp sim_recordings.cpp lio_replay.cpp)
  target_link_libraries(peral_odometry_simrec PUBLIC peral::odometry_core
    PRIVATE peral::sim_core peral::recording)
  target_include_directories(peral_odometry_simrec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(peral_odometry_simrec PRIVATE PERAL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  peral_warnings(peral_odometry_simrec)
  add_executable(odometry_record record_tool.cpp)
  target_link_libraries(odometry_record PRIVATE peral_odometry_simrec)
  peral_warnings(odometry_record)
  peral_test(test_odometry_sim SOURCES test_odometry_sim.cpp LIBS peral_odometry_simrec)
  if(TARGET peral::test_support)
    # The recording is played by the player plugin, as `peral play` does.
    peral_test(test_odometry_pipeline SOURCES test_odometry_pipeline.cpp LIBS peral::test_support peral_odometry_simrec)
    add_dependencies(test_odometry_pipeline peral_component_player)
  endif()
  peral_benchmark(bench_odometry SOURCES bench_odometry.cpp LIBS peral_odometry_simrec)
endif()

# Real scan pair: what the registration error is made of (prints a table; not a test).
add_executable(scan_pair_analysis scan_pair_analysis.cpp)
target_link_libraries(scan_pair_analysis PRIVATE peral::odometry_core peral::util)
target_compile_definitions(scan_pair_analysis PRIVATE PERAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
peral_warnings(scan_pair_analysis)
