# Drive controller: tracking PID + oscillation shaping -> wheel commands (+ serial drive driver).
add_library(peral_controller_core STATIC
  core/src/diff_drive.cpp
  core/src/pid.cpp
  core/src/reference_track.cpp
  core/src/tracking_controller.cpp
  core/src/pitch_predictor.cpp
  core/src/oscillation_shaper.cpp
  core/src/pure_pursuit.cpp
  core/src/safety_monitor.cpp
  core/src/drive_controller.cpp)
add_library(peral::controller_core ALIAS peral_controller_core)
target_include_directories(peral_controller_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
peral_warnings(peral_controller_core)
