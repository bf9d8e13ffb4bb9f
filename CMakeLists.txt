cmake_minimum_required(VERSION 3.25)
project(mcvo LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(MCVO_NATIVE "Compile with -march=native" OFF)

# Warnings and optimisation flags travel through interface targets, not globals.
add_library(mcvo_warnings INTERFACE)
target_compile_options(mcvo_warnings INTERFACE -Wall -Wextra)
add_library(mcvo_arch INTERFACE)
if(MCVO_NATIVE)
  target_compile_options(mcvo_arch INTERFACE -march=native)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(OpenImageIO REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(Ceres REQUIRED)

enable_testing()
include(GoogleTest)

# Build identity (core/build_info.hpp): the git state of the source tree is captured at every BUILD,
# not at configure time, into a generated source that is rewritten only when it changes (a new
# commit, other uncommitted edits): an unchanged tree rebuilds nothing. Build type, compiler and
# flags are configure-time facts, passed to core/build_info.cpp as definitions.
find_package(Git QUIET)
set(MCVO_BUILD_IDENTITY_SOURCE ${PROJECT_BINARY_DIR}/generated/build_identity.cpp)
set(MCVO_BUILD_IDENTITY_COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DOUT=${MCVO_BUILD_IDENTITY_SOURCE} -DGIT=${GIT_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/cmake/build_identity.cmake)
execute_process(COMMAND ${MCVO_BUILD_IDENTITY_COMMAND})  # so that the file exists before the first build
add_custom_target(mcvo_build_identity COMMAND ${MCVO_BUILD_IDENTITY_COMMAND}
                  BYPRODUCTS ${MCVO_BUILD_IDENTITY_SOURCE} VERBATIM)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _mcvo_build_type_upper)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_mcvo_build_type_upper}}" MCVO_BUILD_CXX_FLAGS)
set(MCVO_BUILD_DEFINITIONS
    MCVO_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
    MCVO_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
    MCVO_CXX_FLAGS="${MCVO_BUILD_CXX_FLAGS}")
if(MCVO_NATIVE)
  list(APPEND MCVO_BUILD_DEFINITIONS MCVO_NATIVE_BUILD=1)
endif()

# mcvo_add_test(target PREFIX module. SOURCES ... LIBS ...) : one gtest executable, one ctest name per TEST().
function(mcvo_add_test target)
  cmake_parse_arguments(ARG "" "PREFIX" "SOURCES;LIBS" ${ARGN})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main mcvo_warnings)
  target_compile_definitions(${target} PRIVATE MCVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${target} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       TEST_PREFIX "${ARG_PREFIX}"
                       PROPERTIES TIMEOUT 600)
endfunction()

# mcvo_add_forced_isa_run(target EMBREE isa SHADING isa): the whole test executable once more as one
# ctest, <prefix>forced_isa.<embree isa>, with the renderer's SIMD paths forced lower through the
# environment (renderer/isa.hpp). Forcing a lower ISA works on any x86-64 CPU, so a machine with
# AVX-512 also runs what machines with only AVX2 or SSE run.
function(mcvo_add_forced_isa_run target)
  cmake_parse_arguments(ARG "" "PREFIX;EMBREE;SHADING" "" ${ARGN})
  set(name ${ARG_PREFIX}forced_isa.${ARG_EMBREE})
  add_test(NAME ${name} COMMAND ${target})
  set_tests_properties(${name} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 900
    ENVIRONMENT "MCVO_EMBREE_ISA=${ARG_EMBREE};MCVO_SHADING_ISA=${ARG_SHADING}")
endfunction()

# libFuzzer targets (tests/fuzz, clang only, own build folder: scripts/fuzz). Only the libraries the
# parsers live in are configured, instrumented, and built; no unit tests, renderer or VO.
option(MCVO_FUZZ "Build the libFuzzer targets in tests/fuzz (clang++; see tests/fuzz/README.md)" OFF)
if(MCVO_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g -UNDEBUG)  # assertions on: one failing is a finding
  add_link_options(-fsanitize=address,undefined)
  function(mcvo_add_test target)
  endfunction()
  foreach(dir core sim experiments/harness experiments/runner tests/fuzz)
    add_subdirectory(${dir})
  endforeach()
  return()
endif()

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(scenes)
add_subdirectory(renderer)
add_subdirectory(vo)
add_subdirectory(experiments)
add_subdirectory(tests)
