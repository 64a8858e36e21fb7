// raster/check.h: always-on invariant checks, for every room of ohref.
//
// An OHREF_CHECK guards what a pass may assume of its arguments (sizes, formats, indices in
// range): a failure is a programming error, never bad input (bad input is an InputError at the
// boundary, ref/io/error.h). It prints the file, line, the condition and what was expected, and
// aborts.
#pragma once

#include <cstdio>
#include <cstdlib>

namespace ohref {

[[noreturn]] inline void checkFailed(const char* expr, const char* file, int line, const char* what) {
    std::fprintf(stderr, "ohref: internal check failed at %s:%d: %s (%s)\n", file, line, what, expr);
    std::abort();
}

}  // namespace ohref

// Always-on invariant check for pass boundaries (sizes, formats, indices in range).
#define OHREF_CHECK(cond, what) \
    do { if (!(cond)) ::ohref::checkFailed(#cond, __FILE__, __LINE__, what); } while (0)
