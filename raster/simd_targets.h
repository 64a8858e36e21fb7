// raster/simd_targets.h: which Highway targets the vector forms (post/*_simd.cpp, shading/forward_simd.cpp) are compiled for.
// Included before any Highway header of such a file.
//
// All attainable x86 targets, the portable scalar fallback included (so that a test can force it
// and compare with the others; Highway's HWY_BASELINE_SCALAR: HWY_SCALAR, one lane, under GCC,
// whose EMU128 Highway 1.0 marks broken, EMU128 under clang), except SSSE3: SSE4, AVX2 and AVX-512
// (AVX3) are the ones dispatched to, and a CPU with only SSSE3 runs the fallback. Every target
// gives the same bits (post/sss_simd.h).
#pragma once

#ifndef HWY_COMPILE_ALL_ATTAINABLE
#define HWY_COMPILE_ALL_ATTAINABLE
#endif
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS HWY_SSSE3
#endif
