# Experiment runner: YAML matrix -> child `peral run` processes -> runs.csv, summary.md, plots.

# Small plot library (lines, points, axes, ticks, legend) on cairo: real fonts, PNG/SVG/PDF.
add_library(peral_plot STATIC plot/src/color.cpp plot/src/text.cpp plot/src/ticks.cpp plot/src/line_plot.cpp
                              plot/src/figure.cpp)
add_library(peral::plot ALIAS peral_plot)
target_include_directories(peral_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/plot/include)
target_link_libraries(peral_plot PUBLIC peral::util PRIVATE PkgConfig::CAIRO peral::png)
peral_warnings(peral_plot)

add_library(peral_experiment_core STATIC
  src/experiment_spec.cpp
  src/job.cpp
  src/run_result.cpp
  src/summary.cpp
  src/progress.cpp
  src/plots.cpp
  src/runner.cpp
  src/region.cpp
  src/run_scorer.cpp
  src/child_env.cpp)
add_library(peral::experiment_core ALIAS peral_experiment_core)
target_include_directories(peral_experiment_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(peral_experiment_core PUBLIC yaml-cpp Eigen3::Eigen peral::metrics_core peral::mapping_core peral::plot peral::util Threads::Threads)
peral_warnings(peral_experiment_core)
