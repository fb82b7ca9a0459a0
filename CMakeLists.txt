cmake_minimum_required(VERSION 3.22)
# C is enabled because Debian's PCL config pulls in VTK, which needs it.
project(peral VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_TESTING "Build the tests" ON)
option(PERAL_BENCHMARKS "Build the benchmarks" ON)
# Areas (component + test folders) to build: "all", or a ;-list such as "examples;host;sim".
set(PERAL_AREAS "all" CACHE STRING "Areas to build (all, or a list of component/test folder names)")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(PERAL_PLUGIN_DIR ${CMAKE_BINARY_DIR}/lib/peral)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_BUILD_RPATH ${CMAKE_BINARY_DIR}/lib)
# Installed: bin/ -> ../lib, lib/peral/ plugins -> .., lib/ -> itself (relocatable prefix).
set(CMAKE_INSTALL_RPATH "$ORIGIN/../lib;$ORIGIN/..;$ORIGIN")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(PeralHelpers)

if(BUILD_TESTING)
  enable_testing()
endif()
include(PeralDependencies)

add_subdirectory(idl)
add_subdirectory(components)
add_subdirectory(apps)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
include(PeralInstall)
