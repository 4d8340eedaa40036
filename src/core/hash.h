// Randomness as hash(seed, element id), so the output does not depend on thread count or
// processing order (pbrt-v4 style).
#pragma once
#include <cstdint>

namespace panomap {

inline uint64_t mix64(uint64_t z) {
  // splitmix64 finaliser
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

inline uint64_t hash(uint64_t seed, uint64_t id, uint64_t stream = 0) {
  return mix64(mix64(seed ^ mix64(id)) ^ (stream * 0x632be59bd9b4e019ull));
}

// Uniform in [0, 1).
inline float hash_float(uint64_t seed, uint64_t id, uint64_t stream = 0) {
  return float(hash(seed, id, stream) >> 40) * (1.0f / 16777216.0f);
}

}  // namespace panomap
