# Robot soak equipment: the drive board's side of the serial link on a pty, and a monitor that
# measures a running robot process from outside (./dev soak, tests/soak).
add_library(peral_soak_core STATIC core/src/latency_stats.cpp core/src/process_sampler.cpp)
add_library(peral::soak_core ALIAS peral_soak_core)
target_include_directories(peral_soak_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
peral_warnings(peral_soak_core)

peral_component(TYPE drive_board_emulator SOURCES drive_board_emulator_component.cpp LIBS peral::controller_core peral::controller_io)
peral_component(TYPE soak_monitor SOURCES soak_monitor_component.cpp LIBS peral::soak_core peral::util)
