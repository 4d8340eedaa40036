#pragma once
// Four lanes of floats or ints (GCC/Clang vector extensions; SSE2 on baseline x86-64). Each
// operation is the scalar one per lane, correctly rounded, so four lanes give the scalar code's
// bits (issue 43: the same pixels on every machine).
#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace panomap {

using F4 = float __attribute__((vector_size(16)));
using I4 = int32_t __attribute__((vector_size(16)));

inline F4 select(I4 take_b, F4 a, F4 b) {  // per lane: take_b ? b : a
  return F4(((I4)b & take_b) | ((I4)a & ~take_b));
}
inline F4 abs4(F4 a) {
  return F4((I4)a & I4{0x7fffffff, 0x7fffffff, 0x7fffffff, 0x7fffffff});
}
// As std::max: b only where a < b.
inline F4 max4(F4 a, F4 b) {
  return select(a < b, a, b);
}
inline F4 sqrt4(F4 a) {  // correctly rounded, as std::sqrt
#if defined(__SSE2__)
  return F4(_mm_sqrt_ps(__m128(a)));
#else
  for (int l = 0; l < 4; ++l) a[l] = std::sqrt(a[l]);
  return a;
#endif
}

}  // namespace panomap
