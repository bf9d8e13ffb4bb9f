# Every source is listed: a missing file is a configure error, never a silently smaller build.
set(MCVO_CORE_SOURCES se3.cpp camera.cpp rig.cpp error.cpp config.cpp fs.cpp cpu.cpp trajectory_io.cpp
  build_info.cpp frame_prefetch.cpp rig_overlap.cpp ${MCVO_BUILD_IDENTITY_SOURCE})
set(MCVO_CORE_TESTS se3_test.cpp frame_prefetch_test.cpp rig_overlap_test.cpp camera_test.cpp rig_test.cpp config_test.cpp fs_test.cpp trajectory_io_test.cpp)

add_library(mcvo_core ${MCVO_CORE_SOURCES})
add_library(mcvo::core ALIAS mcvo_core)
# The git state is captured at every build (top-level CMakeLists.txt, cmake/build_identity.cmake).
add_dependencies(mcvo_core mcvo_build_identity)
set_source_files_properties(build_info.cpp PROPERTIES COMPILE_DEFINITIONS "${MCVO_BUILD_DEFINITIONS}")
target_include_directories(mcvo_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mcvo_core PUBLIC Eigen3::Eigen yaml-cpp mcvo_arch Threads::Threads PRIVATE mcvo_warnings)

mcvo_add_test(mcvo_core_tests PREFIX core. SOURCES ${MCVO_CORE_TESTS} LIBS mcvo::core)
