# Per-test ctest timeout [s] of peral_test's tests: 300 in the default build; ./dev test --sanitize
# and --tsan raise it (TSan runs the odometry's closed-loop sims 10-20x slower: 149-240 s each).
set(PERAL_TEST_TIMEOUT 300 CACHE STRING "ctest TIMEOUT of each peral_test test [s]")
# Shared CMake helpers: one warnings function, one way to declare a component plugin,
# a test, a benchmark.

# -Wconversion -Wshadow as GCC defines them (the toolchain of every build but the fuzz targets);
# clang's -Wconversion also means -Wsign-conversion, which this tree does not aim at.
function(peral_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror
                                           $<$<CXX_COMPILER_ID:GNU>:-Wconversion -Wshadow>)
endfunction()

# peral_component(TYPE <type> SOURCES ... [LIBS ...])
# Builds the plugin lib/peral/libperal_component_<type>.so that the host dlopens by type name.
# Plugins left in PERAL_PLUGIN_DIR are installed (cmake/PeralInstall.cmake); test-only plugins
# move their LIBRARY_OUTPUT_DIRECTORY elsewhere and are not.
include(PeralPlugin)
function(peral_component)
  cmake_parse_arguments(PC "" "TYPE" "SOURCES;LIBS" ${ARGN})
  set(target peral_component_${PC_TYPE})
  peral_plugin_library(${target} TYPE ${PC_TYPE} SOURCES ${PC_SOURCES} LIBS ${PC_LIBS})
  set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PERAL_PLUGIN_DIR})
  peral_warnings(${target})
  add_dependencies(peral_plugins ${target})
  set_property(GLOBAL APPEND PROPERTY PERAL_PLUGIN_TARGETS ${target})
endfunction()

# peral_test(<name> [SERIAL] SOURCES ... [LIBS ...]): a GoogleTest executable discovered by ctest.
# SERIAL: its tests never run beside others (multi-process timing-sensitive tests).
function(peral_test name)
  if(NOT BUILD_TESTING)
    return()
  endif()
  cmake_parse_arguments(PT "SERIAL" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${PT_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main peral::util ${PT_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)  # header-only helpers
  target_compile_definitions(${name} PRIVATE
    PERAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    PERAL_PLUGIN_DIR="${PERAL_PLUGIN_DIR}"
    PERAL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  peral_warnings(${name})
  add_dependencies(${name} peral_plugins)
  set(serial FALSE)
  if(PT_SERIAL)
    set(serial TRUE)
  endif()
  # PERAL_LOCALHOST_ONLY: no test sends DDS discovery off this machine (a test that exercises the
  # defaults unsets it inside a network namespace of its own).
  # ctest names start with the area (tests/<area>/): `ctest -R '^mapping\.'` runs the mapping tests.
  file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR})
  string(REGEX REPLACE "/.*" "" area "${rel}")
  gtest_discover_tests(${name} TEST_PREFIX "${area}." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT ${PERAL_TEST_TIMEOUT} RUN_SERIAL ${serial} ENVIRONMENT PERAL_LOCALHOST_ONLY=1)
endfunction()

# peral_pin_tests_to_loopback(): the tests this directory made with add_test() so far get
# PERAL_LOCALHOST_ONLY=1, as peral_test() gives its own: no test sends DDS discovery off this
# machine. Call it last in every CMakeLists.txt that uses add_test(); the ctest
# Loopback.EveryTestPinsDdsToLoopback fails for any test without it.
function(peral_pin_tests_to_loopback)
  get_property(tests DIRECTORY PROPERTY TESTS)
  if(tests)
    set_property(TEST ${tests} APPEND PROPERTY ENVIRONMENT PERAL_LOCALHOST_ONLY=1)
  endif()
endfunction()

# peral_benchmark(<name> SOURCES ... [LIBS ...]): a Google Benchmark executable (not a test).
function(peral_benchmark name)
  if(NOT PERAL_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(PB "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${PB_SOURCES})
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${PB_LIBS})
  target_compile_definitions(${name} PRIVATE
    PERAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    PERAL_PLUGIN_DIR="${PERAL_PLUGIN_DIR}")
  peral_warnings(${name})
endfunction()
