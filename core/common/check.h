#pragma once
// Programming errors (a broken invariant) abort with context in every build type.
// Bad input from files, users or links is never checked with this: it throws an
// InputError (errors.h) at the boundary.

#include <cstdio>
#include <cstdlib>

#define PARALLAX_CHECK(cond)                                                              \
  do {                                                                                    \
    if (!(cond)) {                                                                        \
      std::fprintf(stderr, "%s:%d: PARALLAX_CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                       \
    }                                                                                     \
  } while (false)
