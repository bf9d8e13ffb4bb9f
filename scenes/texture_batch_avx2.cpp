// shade_surfaces() compiled for AVX2 (8 lanes per vector; see CMakeLists.txt for the flags).
// Only called when the CPU reports AVX2 (texture_batch.cpp).
#define MCVO_BATCH_NS avx2
#define MCVO_BATCH_WIDTH 8
#include "scenes/texture_batch_impl.hpp"
