# Mapping tests: completeness, insertion, files, detector, tracker (+ component, CLI when available).
peral_test(mapping_core_test
  SOURCES test_completeness.cpp test_mapper.cpp test_map_changes.cpp test_see_through.cpp test_map_files.cpp test_detector.cpp test_return_heights.cpp test_tracker.cpp test_map_cli.cpp
  LIBS peral::mapping_core peral::sim_core)
peral_benchmark(bench_mapping SOURCES bench_mapping.cpp LIBS peral::mapping_core peral::sim_core)
if(TARGET peral::test_support)
  peral_test(mapping_component_test SOURCES test_mapping_component.cpp LIBS peral::test_support peral::mapping_core)
endif()
peral_benchmark(bench_detector SOURCES bench_detector.cpp LIBS peral::mapping_core peral::sim_core)
# The detector on maps the simulated platforms build in the ground-target worlds (one test per
# world x platform; ~20 s of simulation each).
peral_test(mapping_detector_sim_test SOURCES test_detector_sim.cpp LIBS peral::mapping_core peral::sim_core)
# The detector's clustering against PCL's Euclidean cluster extraction (kd-tree), its reference.
peral_test(detector_clusters_test SOURCES test_detector_clusters.cpp
  LIBS peral::mapping_core ${PCL_COMMON_LIBRARIES} ${PCL_SEARCH_LIBRARIES} ${PCL_SEGMENTATION_LIBRARIES} ${PCL_KDTREE_LIBRARIES})
target_include_directories(detector_clusters_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(detector_clusters_test PRIVATE ${PCL_DEFINITIONS})
target_include_directories(detector_clusters_test PRIVATE ${CMAKE_SOURCE_DIR}/components/mapping/core/src)
peral_test(octree_binary_test SOURCES test_octree_binary.cpp LIBS peral::mapping_core)
