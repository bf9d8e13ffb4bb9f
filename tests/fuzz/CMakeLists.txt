# libFuzzer targets for every parser of outside input (see README.md). Included from the top-level
# CMakeLists.txt only when MCVO_FUZZ is ON; configure with clang++ in build-fuzz (scripts/fuzz does).
# The top-level block compiles the project's libraries with -fsanitize=fuzzer-no-link,address,undefined;
# building the target mcvo_fuzz_all builds only the libraries these targets link (core, sim, harness,
# runner), never the renderer or the VO.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "MCVO_FUZZ needs clang++ (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

add_custom_target(mcvo_fuzz_all)

# mcvo_add_fuzzer(name SOURCES ... LIBS ...)
function(mcvo_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} mcvo_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(mcvo_fuzz_all ${name})
endfunction()

mcvo_add_fuzzer(fuzz_scenario SOURCES fuzz_scenario.cpp LIBS mcvo::sim)
mcvo_add_fuzzer(fuzz_dataset_yaml SOURCES fuzz_dataset_yaml.cpp LIBS mcvo::sim)
mcvo_add_fuzzer(fuzz_csv_tables SOURCES fuzz_csv_tables.cpp LIBS mcvo::sim)
mcvo_add_fuzzer(fuzz_kitti SOURCES fuzz_kitti.cpp LIBS mcvo::sim)
mcvo_add_fuzzer(fuzz_trajectory SOURCES fuzz_trajectory.cpp LIBS mcvo::core)
mcvo_add_fuzzer(fuzz_gmm_table SOURCES fuzz_gmm_table.cpp LIBS mcvo::harness)
mcvo_add_fuzzer(fuzz_sweep SOURCES fuzz_sweep.cpp LIBS mcvo::runner)
