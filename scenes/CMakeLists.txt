# mcvo::scenes: scene description, procedural city, materials and procedural textures (core only).
add_library(mcvo_scenes scene.cpp texture.cpp texture_batch.cpp texture_batch_avx2.cpp texture_batch_avx512.cpp city.cpp scene_config.cpp)
add_library(mcvo::scenes ALIAS mcvo_scenes)
target_include_directories(mcvo_scenes PUBLIC ${PROJECT_SOURCE_DIR})
# OBJ meshes are parsed by Debian's tinyobjloader (libtinyobjloader-dev).
find_package(tinyobjloader REQUIRED)
target_link_libraries(mcvo_scenes PUBLIC mcvo::core PRIVATE mcvo_warnings tinyobjloader::tinyobjloader)
# No errno or FP-exception semantics needed: lets sqrt/floor inline (same values, no fast-math).
target_compile_options(mcvo_scenes PRIVATE -O3 -fno-math-errno -fno-trapping-math)
# The AVX2 and AVX-512 builds of the batched shading (dispatched at run time); no FMA contraction,
# so they give the same bits as the scalar and SSE2 code (-mfma only because Eigen's headers
# demand it next to -mavx512f).
set_source_files_properties(texture_batch_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma;-ffp-contract=off")
set_source_files_properties(texture_batch_avx512.cpp PROPERTIES COMPILE_OPTIONS
                            "-mavx512f;-mavx512dq;-mavx512bw;-mavx512vl;-mfma;-ffp-contract=off")

mcvo_add_test(mcvo_scenes_tests PREFIX scenes.
  SOURCES scene_test.cpp texture_test.cpp city_test.cpp
  LIBS mcvo::scenes)
