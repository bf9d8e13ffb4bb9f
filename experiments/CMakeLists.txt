# mcvo::harness: association, alignment, metrics, GMM, reports.
# Sources are listed explicitly; a missing file is a configure error.
add_subdirectory(harness)
add_subdirectory(runner)

add_executable(mcvo
  cli/main.cpp cli/scenario_cmd.cpp cli/render_cmd.cpp cli/run_cmd.cpp cli/eval_cmd.cpp
  cli/experiment_cmd.cpp cli/window_bench_cmd.cpp
  cli/stereo_bench_cmd.cpp)
target_link_libraries(mcvo PRIVATE mcvo::core mcvo::sim mcvo::scenes mcvo::renderer mcvo::vo mcvo::harness
                                   mcvo::runner CLI11::CLI11 mcvo_warnings)
