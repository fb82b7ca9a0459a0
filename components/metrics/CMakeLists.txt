# Experiment metrics: pure core (tracking error, ATE, energy, detection, completeness series,
# result files) and the "metrics" component that records a run and writes its result files.
add_library(peral_metrics_core STATIC
  core/src/pose_sample.cpp
  core/src/reference_path.cpp
  core/src/tracking_error.cpp
  core/src/ate.cpp
  core/src/tum_writer.cpp
  core/src/energy.cpp
  core/src/detection.cpp
  core/src/false_targets.cpp
  core/src/completeness_series.cpp
  core/src/run_metrics.cpp
  core/src/run_verdict.cpp
  core/src/run_csv.cpp
  core/src/atomic_file.cpp)
add_library(peral::metrics_core ALIAS peral_metrics_core)
target_include_directories(peral_metrics_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_link_libraries(peral_metrics_core PUBLIC peral::util Eigen3::Eigen yaml-cpp)
peral_warnings(peral_metrics_core)

peral_component(TYPE metrics SOURCES metrics_component.cpp LIBS peral::metrics_core)
