# mcvo::renderer: Embree scene, rays through core's camera models, lighting, sensor model,
# and (with mcvo::sim) the in-memory RenderedStream.
add_library(mcvo_renderer settings.cpp isa.cpp sensor.cpp renderer.cpp stream.cpp)
add_library(mcvo::renderer ALIAS mcvo_renderer)
target_include_directories(mcvo_renderer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mcvo_renderer PUBLIC mcvo::core mcvo::sim mcvo::scenes embree TBB::tbb
                      OpenImageIO::OpenImageIO PRIVATE mcvo_warnings)
# No errno or FP-exception semantics needed: lets sqrt/floor inline (same values, no fast-math).
target_compile_options(mcvo_renderer PRIVATE -O3 -fno-math-errno -fno-trapping-math)

mcvo_add_test(mcvo_renderer_tests PREFIX renderer.
  SOURCES renderer_test.cpp isa_test.cpp sensor_test.cpp settings_test.cpp stream_test.cpp
  LIBS mcvo::renderer)

# The ISA matrix in ctest: the whole renderer suite again forced to avx2 and to sse4.2 / sse2.
mcvo_add_forced_isa_run(mcvo_renderer_tests PREFIX renderer. EMBREE avx2 SHADING avx2)
mcvo_add_forced_isa_run(mcvo_renderer_tests PREFIX renderer. EMBREE sse4.2 SHADING sse2)
