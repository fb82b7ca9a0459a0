# Planner: reference trajectories (figure-8, circle, oval, file) and goal navigation (OctoMap
# costmap + A*).

add_library(peral_planner_core STATIC
  core/src/trajectory_generator.cpp
  core/src/costmap.cpp
  core/src/costmap_builder.cpp
  core/src/astar_planner.cpp
  core/src/goal_navigator.cpp)
add_library(peral::planner_core ALIAS peral_planner_core)
target_include_directories(peral_planner_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_include_directories(peral_planner_core SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(peral_planner_core PUBLIC ${OCTOMAP_LIBRARIES} peral::util)
peral_warnings(peral_planner_core)

peral_component(TYPE planner SOURCES planner_component.cpp LIBS peral::planner_core)
