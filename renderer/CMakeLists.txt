# mcvo::renderer: Embree scene, rays through core's camera models, lighting, sensor model,
# and (with mcvo::sim) the in-memory RenderedStream.
set(MCVO_RENDERER_SOURCES settings.cpp isa.cpp sensor.cpp renderer.cpp)
if(TARGET mcvo_sim)
  list(APPEND MCVO_RENDERER_SOURCES stream.cpp)
endif()
add_library(mcvo_renderer ${MCVO_RENDERER_SOURCES})
add_library(mcvo::renderer ALIAS mcvo_renderer)
target_include_directories(mcvo_renderer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mcvo_renderer PUBLIC mcvo::core mcvo::scenes embree TBB::tbb OpenImageIO::OpenImageIO
                      PRIVATE mcvo_warnings)
# No errno or FP-exception semantics needed: lets sqrt/floor inline (same values, no fast-math).
target_compile_options(mcvo_renderer PRIVATE -O3 -fno-math-errno -fno-trapping-math)
if(TARGET mcvo_sim)
  target_link_libraries(mcvo_renderer PUBLIC mcvo::sim)
endif()

set(MCVO_RENDERER_TESTS renderer_test.cpp isa_test.cpp sensor_test.cpp settings_test.cpp)
if(TARGET mcvo_sim)
  list(APPEND MCVO_RENDERER_TESTS stream_test.cpp)
endif()
mcvo_add_test(mcvo_renderer_tests PREFIX renderer.
  SOURCES ${MCVO_RENDERER_TESTS}
  LIBS mcvo::renderer)

# The ISA matrix in ctest: the whole renderer suite again forced to avx2 and to sse4.2 / sse2.
mcvo_add_forced_isa_run(mcvo_renderer_tests PREFIX renderer. EMBREE avx2 SHADING avx2)
mcvo_add_forced_isa_run(mcvo_renderer_tests PREFIX renderer. EMBREE sse4.2 SHADING sse2)
