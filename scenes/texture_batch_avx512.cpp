// shade_surfaces() compiled for AVX-512 (16 lanes per vector, one vector per ray packet; see
// CMakeLists.txt for the flags). Only called when the CPU reports AVX-512 F/DQ/BW/VL
// (texture_batch.cpp).
#define MCVO_BATCH_NS avx512
#define MCVO_BATCH_WIDTH 16
#include "scenes/texture_batch_impl.hpp"
