# Hostile input (issue 13).
# - In the default build: regression tests for every crash found (hostile_input_tests), and ctest
#   drivers that build the libFuzzer targets in their own clang build dir (<build>/fuzz, via
#   fuzz.sh) and run each for a few seconds (fuzz.<target>). Skipped when clang's libFuzzer is absent.
# - Configured on its own (`cmake -S tests/fuzz`, clang): the fuzz targets only, every source
#   instrumented with -fsanitize=fuzzer-no-link,address,undefined.
set(PERAL_FUZZ_TARGETS cloud_view pcd lzf octree livox serial mcap http mesh yaml world near_ground)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.22)
  project(peral_fuzz C CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  get_filename_component(PERAL_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
  find_program(CCACHE_PROGRAM ccache)
  if(CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  endif()
  set(san "-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer")
  set(CMAKE_CXX_FLAGS "${CMAKE_CXX_FLAGS} -fsanitize=fuzzer-no-link ${san} -g")
  set(CMAKE_SHARED_LINKER_FLAGS "${CMAKE_SHARED_LINKER_FLAGS} ${san}")
  set(CMAKE_EXE_LINKER_FLAGS "${CMAKE_EXE_LINKER_FLAGS} ${san}")
  set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
  set(CMAKE_BUILD_RPATH ${CMAKE_BINARY_DIR}/lib)
  set(PERAL_PLUGIN_DIR ${CMAKE_BINARY_DIR}/lib/peral)
  list(APPEND CMAKE_MODULE_PATH ${PERAL_ROOT}/cmake)
  include(PeralHelpers)
  set(PERAL_DEPS_MINIMAL ON)
  include(PeralDependencies)
  add_custom_target(peral_plugins)
  add_subdirectory(${PERAL_ROOT}/idl idl)
  add_subdirectory(${PERAL_ROOT}/components/sdk sdk)
  add_subdirectory(${PERAL_ROOT}/components/lidar_ingest lidar_ingest)
  add_custom_target(fuzzers)
  foreach(t ${PERAL_FUZZ_TARGETS})
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
    peral_warnings(fuzz_${t})
    add_dependencies(fuzzers fuzz_${t})
  endforeach()
  target_link_libraries(fuzz_cloud_view PRIVATE peral::sdk)
  target_link_libraries(fuzz_pcd PRIVATE peral::util)
  target_link_libraries(fuzz_lzf PRIVATE peral::util)
  target_link_libraries(fuzz_octree PRIVATE peral::util ${OCTOMAP_LIBRARIES})
  target_include_directories(fuzz_octree SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(fuzz_livox PRIVATE peral::lidar_ingest_core)
  # The serial decoder alone (the controller core would bring the whole controller along).
  target_sources(fuzz_serial PRIVATE ${PERAL_ROOT}/components/controller/core/src/serial_protocol.cpp)
  target_include_directories(fuzz_serial PRIVATE ${PERAL_ROOT}/components/controller/core/include)
  # MCAP files through TopicReader: the reader core and the CDR decoding of the recording library
  # (its CMakeLists embeds idl/ and builds the recorder plugins, which the fuzzer does not need).
  set(rec ${PERAL_ROOT}/components/recording)
  target_sources(fuzz_mcap PRIVATE ${rec}/core/src/mcap_reader.cpp ${rec}/core/src/crc32.cpp
                 ${rec}/src/topic_reader.cpp ${rec}/src/recordable_types.cpp)
  target_include_directories(fuzz_mcap PRIVATE ${rec}/core/include ${rec}/include)
  target_link_libraries(fuzz_mcap PRIVATE peral::sdk)
  # The station's HTTP request parser alone (the station core brings OctoMap and the web assets).
  target_sources(fuzz_http PRIVATE ${PERAL_ROOT}/components/station/core/src/http_request.cpp)
  target_include_directories(fuzz_http PRIVATE ${PERAL_ROOT}/components/station/core/include)
  # The adaptive controller's map/octomap decoder alone (NearGroundCells: no OcTree built), checked
  # against the structural octree check.
  target_sources(fuzz_near_ground PRIVATE ${PERAL_ROOT}/components/controller/core/src/near_ground_cells.cpp
                 ${PERAL_ROOT}/components/controller/core/src/ground_coverage.cpp)
  target_include_directories(fuzz_near_ground PRIVATE ${PERAL_ROOT}/components/controller/core/include)
  target_include_directories(fuzz_near_ground SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(fuzz_near_ground PRIVATE peral::util ${OCTOMAP_LIBRARIES})
  # World meshes: the OBJ/PLY loader and the materials it names (not the Embree ray caster).
  set(sim ${PERAL_ROOT}/components/sim/core)
  target_sources(fuzz_mesh PRIVATE ${sim}/src/triangle_mesh.cpp ${sim}/src/material.cpp)
  target_include_directories(fuzz_mesh PRIVATE ${sim}/include)
  target_link_libraries(fuzz_mesh PRIVATE Eigen3::Eigen)
  # World files: the YAML world loader with the mesh loader (no ray caster).
  target_sources(fuzz_world PRIVATE ${sim}/src/world.cpp ${sim}/src/triangle_mesh.cpp
                 ${sim}/src/material.cpp)
  target_include_directories(fuzz_world PRIVATE ${sim}/include)
  target_link_libraries(fuzz_world PRIVATE Eigen3::Eigen yaml-cpp)
  target_compile_definitions(fuzz_world PRIVATE PERAL_SOURCE_DIR="${PERAL_ROOT}"
                             PERAL_WORLDS_DIR="${PERAL_ROOT}/config/worlds")
  # Host configs: the parser and the param binding of the host (not its DDS and plugin parts).
  set(host ${PERAL_ROOT}/apps/peral/host)
  target_sources(fuzz_yaml PRIVATE ${host}/src/host_config.cpp ${host}/src/param_binder.cpp
                 ${host}/src/config_locator.cpp)
  target_include_directories(fuzz_yaml PRIVATE ${host}/include ${host}/src)
  target_link_libraries(fuzz_yaml PRIVATE peral::sdk)
  return()
endif()

peral_test(hostile_input_tests SOURCES test_hostile_input.cpp LIBS peral::test_support peral::util ${OCTOMAP_LIBRARIES})
target_include_directories(hostile_input_tests SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
# Cores of other areas (world meshes, odometry deskew): their cases when those areas are built.
peral_test(hostile_core_tests SOURCES test_hostile_cores.cpp)
if(TARGET peral::sim_core)
  target_link_libraries(hostile_core_tests PRIVATE peral::sim_core)
  target_compile_definitions(hostile_core_tests PRIVATE PERAL_HAVE_SIM)
endif()
if(TARGET peral::odometry_core)
  target_link_libraries(hostile_core_tests PRIVATE peral::odometry_core)
  target_compile_definitions(hostile_core_tests PRIVATE PERAL_HAVE_ODOMETRY)
endif()

# Short fuzz runs in ctest (PERAL_FUZZ_SECONDS each, default 5); `./dev fuzz [SECONDS]` runs longer.
set(PERAL_FUZZ_SECONDS 5 CACHE STRING "Seconds per fuzz target in ctest (0: do not register the fuzz tests)")
find_program(PERAL_CLANGXX clang++)
execute_process(COMMAND ${PERAL_CLANGXX} -print-file-name=libclang_rt.fuzzer-x86_64.a OUTPUT_VARIABLE libfuzzer
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(PERAL_FUZZ_SECONDS GREATER 0 AND PERAL_CLANGXX AND EXISTS "${libfuzzer}")
  set(fuzz_dir ${CMAKE_BINARY_DIR}/fuzz)
  add_test(NAME fuzz.build COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz.sh build ${fuzz_dir})
  set_tests_properties(fuzz.build PROPERTIES FIXTURES_SETUP fuzz_binaries TIMEOUT 3600)
  foreach(t ${PERAL_FUZZ_TARGETS})
    add_test(NAME fuzz.${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz.sh run ${fuzz_dir} ${t} ${PERAL_FUZZ_SECONDS})
    set_tests_properties(fuzz.${t} PROPERTIES FIXTURES_REQUIRED fuzz_binaries TIMEOUT 300)
  endforeach()
elseif(PERAL_FUZZ_SECONDS GREATER 0)
  message(STATUS "fuzz: clang++ with libFuzzer not found (clang, libclang-rt-14-dev): fuzz.* tests not registered")
endif()
peral_pin_tests_to_loopback()
