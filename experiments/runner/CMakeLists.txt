# mcvo::runner: experiment orchestration (job queue over child processes, sweeps, summaries,
# reports) behind `mcvo demo`, `mcvo sweep`, `mcvo bench e2e`.
add_library(mcvo_runner
  process.cpp job_queue.cpp sweep.cpp summary.cpp report.cpp experiments.cpp stats.cpp)
add_library(mcvo::runner ALIAS mcvo_runner)
target_include_directories(mcvo_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mcvo_runner
  PUBLIC mcvo::core Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs mcvo_warnings)
target_compile_definitions(mcvo_runner
  PRIVATE MCVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  # experiments/cli/experiment_cmd.cpp registers its commands only when linked with this library.
  INTERFACE MCVO_HAVE_RUNNER=1)

mcvo_add_test(mcvo_runner_tests PREFIX experiments.
  SOURCES job_queue_test.cpp sweep_test.cpp summary_test.cpp report_test.cpp stats_test.cpp
  LIBS mcvo::runner nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs)

# Provenance (core/build_info.hpp): every result names the binary that made it.
add_test(NAME experiments.provenance.EveryResultNamesTheBinary
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/testdata/provenance_binary_test.sh)
add_test(NAME experiments.provenance.BuildIdentityTracksCommitAndEdits
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/testdata/provenance_dirty_test.sh)
add_test(NAME experiments.provenance.DemoLeavesAFreshCloneClean
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/testdata/demo_clean_clone_test.sh)
add_test(NAME experiments.provenance.KittiReportIsGeneratedFromItsFiles
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/testdata/kitti_report_test.sh)
set_tests_properties(experiments.provenance.EveryResultNamesTheBinary experiments.provenance.BuildIdentityTracksCommitAndEdits
                     experiments.provenance.DemoLeavesAFreshCloneClean experiments.provenance.KittiReportIsGeneratedFromItsFiles
  PROPERTIES ENVIRONMENT "MCVO=$<TARGET_FILE:mcvo>;SRC=${PROJECT_SOURCE_DIR};CMAKE=${CMAKE_COMMAND}" TIMEOUT 300)
set_tests_properties(experiments.provenance.KittiReportIsGeneratedFromItsFiles PROPERTIES SKIP_RETURN_CODE 77)
