# Mapping: OctoMap occupancy map, completeness against a reference, ground-target detector.

add_library(peral_mapping_core STATIC
  core/src/voxel_set.cpp
  core/src/completeness_evaluator.cpp
  core/src/occupancy_mapper.cpp
  core/src/completeness_tracker.cpp
  core/src/occupied_index.cpp
  core/src/see_through_walker.cpp
  core/src/see_through_bound.cpp
  core/src/last_hit_index.cpp
  core/src/map_files.cpp
  core/src/body_shape.cpp
  core/src/ground_target_detector.cpp
  core/src/return_heights.cpp
  core/src/euclidean_clusters.cpp
  core/src/target_tracker.cpp
  core/src/octree_binary.cpp)
add_library(peral::mapping_core ALIAS peral_mapping_core)
target_include_directories(peral_mapping_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_include_directories(peral_mapping_core SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
# No PCL: the detector's clustering is its own (euclidean_clusters.hpp; PCL is its test's reference).
target_link_libraries(peral_mapping_core PUBLIC peral::util ${OCTOMAP_LIBRARIES} Eigen3::Eigen)
peral_warnings(peral_mapping_core)

peral_component(TYPE mapping SOURCES mapping_component.cpp LIBS peral::mapping_core)
