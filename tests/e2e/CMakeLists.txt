# End-to-end regression: render a short low-resolution sequence in memory, run the full VO
# synchronously, score it with the harness, assert drift and success from measured values.
mcvo_add_test(mcvo_e2e_tests PREFIX e2e.
  SOURCES e2e_test.cpp
  LIBS mcvo::renderer mcvo::sim mcvo::vo mcvo::harness)
# The same tests on the SIMD paths of an AVX2 machine (the ones that crashed there before).
mcvo_add_forced_isa_run(mcvo_e2e_tests PREFIX e2e. EMBREE avx2 SHADING avx2)
