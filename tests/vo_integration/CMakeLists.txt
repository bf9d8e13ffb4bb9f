# VO on rendered frames (renderer's in-memory RenderedStream), owner: tracker.
mcvo_add_test(mcvo_vo_integration_tests PREFIX vo_integration.
  SOURCES vo_integration_test.cpp
  LIBS mcvo::vo mcvo::renderer mcvo::sim)
# The same tests on the SIMD paths of an AVX2 machine (the ones that crashed there before).
mcvo_add_forced_isa_run(mcvo_vo_integration_tests PREFIX vo_integration. EMBREE avx2 SHADING avx2)
