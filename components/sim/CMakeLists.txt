# Simulator: world + robot platforms + MID360 + IMU. Core is DDS-free (peral::sim_core).

add_library(peral_sim_core STATIC
  core/src/material.cpp
  core/src/triangle_mesh.cpp
  core/src/world.cpp
  core/src/ray_caster.cpp
  core/src/mid360_model.cpp
  core/src/return_model.cpp
  core/src/imu_model.cpp
  core/src/command_link.cpp
  core/src/wheel_encoder.cpp
  core/src/sphere_dynamics.cpp
  core/src/mecanum_base.cpp
  core/src/quadruped_base.cpp
  core/src/rigid_parts.cpp
  core/src/platform_specs.cpp
  core/src/platform.cpp
  core/src/simulator.cpp
  core/src/reference_scan.cpp
  core/src/world_preview.cpp)
add_library(peral::sim_core ALIAS peral_sim_core)
target_include_directories(peral_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_include_directories(peral_sim_core SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(peral_sim_core PUBLIC Eigen3::Eigen peral::util PRIVATE yaml-cpp embree ${OCTOMAP_LIBRARIES} peral::png)
target_compile_definitions(peral_sim_core PRIVATE PERAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
peral_warnings(peral_sim_core)

peral_component(TYPE sim SOURCES sim_component.cpp LIBS peral::sim_core)
# Embree (via TBB) keeps worker threads alive after its device is released; if the host
# dlcloses the plugin, those threads would run unmapped code. Never unload this plugin.
target_link_options(peral_component_sim PRIVATE -Wl,-z,nodelete)
