# mcvo::vo — multi-camera direct sparse VO: pyramids, point selection, tracker, keyframes,
# depth initialisation, local mapper integration. Never links sim/scenes/renderer.
option(MCVO_VO_MAPPING "Build and link vo/mapping (plane sweep, window optimizer)" ON)
if(MCVO_VO_MAPPING AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mapping/CMakeLists.txt)
  add_subdirectory(mapping)
endif()

add_library(mcvo_vo STATIC
  options.cpp pyramid.cpp selection.cpp tracker.cpp depth_init.cpp synthetic.cpp local_mapper.cpp
  system.cpp run_output.cpp)
add_library(mcvo::vo ALIAS mcvo_vo)
target_include_directories(mcvo_vo PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mcvo_vo
  PUBLIC mcvo::core opencv_core opencv_imgproc opencv_imgcodecs Ceres::ceres Threads::Threads
  PRIVATE mcvo_warnings)
target_include_directories(mcvo_vo SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# Use the mapper's units when they are built (their sources listed in mapping/CMakeLists.txt).
if(MCVO_VO_MAPPING AND TARGET mcvo_vo_mapping)
  target_link_libraries(mcvo_vo PUBLIC mcvo_vo_mapping)
  get_target_property(_mapping_sources mcvo_vo_mapping SOURCES)
  if("plane_sweep.cpp" IN_LIST _mapping_sources)
    target_compile_definitions(mcvo_vo PRIVATE MCVO_VO_HAVE_PLANE_SWEEP=1)
  endif()
  if("window_optimizer.cpp" IN_LIST _mapping_sources)
    target_compile_definitions(mcvo_vo PUBLIC MCVO_VO_HAVE_WINDOW_OPTIMIZER=1)
  endif()
endif()

mcvo_add_test(mcvo_vo_tests PREFIX vo.
  SOURCES options_test.cpp pyramid_test.cpp selection_test.cpp tracker_test.cpp system_test.cpp
          local_mapper_test.cpp
  LIBS mcvo::vo)

# Memory over a long run on the synthetic world (docs/robustness.md); not a test, a measurement.
add_executable(mcvo_vo_soak tools/soak_main.cpp)
target_link_libraries(mcvo_vo_soak PRIVATE mcvo::vo mcvo_warnings)
