# mcvo::vo — multi-camera direct sparse VO: pyramids, point selection, tracker, keyframes,
# depth initialisation, local mapper integration. Never links sim/scenes/renderer.
add_subdirectory(mapping)

add_library(mcvo_vo STATIC
  options.cpp pyramid.cpp selection.cpp tracker.cpp depth_init.cpp rig_stereo.cpp synthetic.cpp
  local_mapper.cpp system.cpp run_output.cpp soak.cpp)
add_library(mcvo::vo ALIAS mcvo_vo)
target_include_directories(mcvo_vo PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mcvo_vo
  PUBLIC mcvo::core opencv_core opencv_imgproc opencv_imgcodecs Ceres::ceres Threads::Threads
  PRIVATE mcvo_warnings)
target_include_directories(mcvo_vo SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# The mapper's units (plane sweep, window optimizer) are part of the VO.
target_link_libraries(mcvo_vo PUBLIC mcvo_vo_mapping)
target_compile_definitions(mcvo_vo PUBLIC MCVO_VO_HAVE_WINDOW_OPTIMIZER=1)

mcvo_add_test(mcvo_vo_tests PREFIX vo.
  SOURCES options_test.cpp pyramid_test.cpp selection_test.cpp tracker_test.cpp system_test.cpp
          local_mapper_test.cpp photometric_test.cpp soak_test.cpp depth_init_test.cpp
  LIBS mcvo::vo)

# Memory over a long run on the synthetic world (docs/robustness.md); not a test, a measurement.
add_executable(mcvo_vo_soak tools/soak_main.cpp)
target_link_libraries(mcvo_vo_soak PRIVATE mcvo::vo mcvo_warnings)
