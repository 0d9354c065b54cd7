// guidefield — internal invariant checks (in the manner of pbrt's CHECK).
//
// GF_CHECK guards conditions that can only fail through a bug in guidefield,
// never through user input (that is validated at the boundary and reported as
// gf::InputError). A failed check aborts with file, line and condition, in
// every build type: the cost is a predictable branch.
#pragma once

#include <cstdio>
#include <cstdlib>

namespace gf::detail {
[[noreturn]] inline void CheckFailed(const char* file, int line, const char* condition) {
  std::fprintf(stderr, "guidefield: internal check failed at %s:%d: %s\n", file, line, condition);
  std::abort();
}
}  // namespace gf::detail

#define GF_CHECK(condition)                                      \
  do {                                                           \
    if (!(condition)) ::gf::detail::CheckFailed(__FILE__, __LINE__, #condition); \
  } while (false)

#define GF_CHECK_LT(a, b) GF_CHECK((a) < (b))
#define GF_CHECK_LE(a, b) GF_CHECK((a) <= (b))
#define GF_CHECK_GE(a, b) GF_CHECK((a) >= (b))
#define GF_CHECK_EQ(a, b) GF_CHECK((a) == (b))
