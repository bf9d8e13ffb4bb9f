# mcvo_vo_mapping: plane-sweep stereo, window optimizer, marginalisation (owner: mapper).
add_library(mcvo_vo_mapping STATIC
  se3_manifold.cpp marginalization.cpp plane_sweep.cpp window_optimizer.cpp native_solver.cpp)
target_include_directories(mcvo_vo_mapping PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mcvo_vo_mapping
  PUBLIC mcvo::core opencv_core opencv_imgproc Ceres::ceres
  PRIVATE TBB::tbb mcvo_warnings)
target_include_directories(mcvo_vo_mapping SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

mcvo_add_test(mcvo_vo_mapping_tests PREFIX vo.mapping.
  SOURCES plane_sweep_test.cpp se3_manifold_test.cpp marginalization_test.cpp window_optimizer_test.cpp
          native_solver_test.cpp
  LIBS mcvo_vo_mapping GTest::gmock)
