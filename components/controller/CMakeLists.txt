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
  core/src/drive_controller.cpp
  core/src/ground_coverage.cpp
  core/src/near_ground_cells.cpp
  core/src/serial_protocol.cpp)
add_library(peral::controller_core ALIAS peral_controller_core)
target_include_directories(peral_controller_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_include_directories(peral_controller_core SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(peral_controller_core PUBLIC ${OCTOMAP_LIBRARIES})
peral_warnings(peral_controller_core)
# The adapters' side: the serial port (termios) serial_drive talks through, the pty the board
# emulator (components/soak) serves.
add_library(peral_controller_io STATIC io/src/serial_port.cpp io/src/pseudo_terminal.cpp)
add_library(peral::controller_io ALIAS peral_controller_io)
target_include_directories(peral_controller_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io/include)
target_link_libraries(peral_controller_io PRIVATE util)  # openpty
peral_warnings(peral_controller_io)

peral_component(TYPE controller SOURCES controller_component.cpp LIBS peral::controller_core peral::util)
peral_component(TYPE serial_drive SOURCES serial_drive_component.cpp LIBS peral::controller_core peral::controller_io)
