// Small fixed-size vectors. World frame: x east, y north, z up, metres.
#pragma once
#include <algorithm>
#include <cmath>

namespace panomap {

struct Vec2 {
  float x = 0, y = 0;
  Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  Vec2 operator*(float s) const { return {x * s, y * s}; }
  bool operator==(const Vec2&) const = default;
};
inline float dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
inline float length(Vec2 a) {
  return std::sqrt(dot(a, a));
}

struct Vec3 {
  float x = 0, y = 0, z = 0;
  Vec3 operator+(Vec3 o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3 operator-(Vec3 o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3 operator-() const { return {-x, -y, -z}; }
  Vec3 operator*(float s) const { return {x * s, y * s, z * s}; }
  Vec3& operator+=(Vec3 o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  bool operator==(const Vec3&) const = default;
};
inline Vec3 operator*(float s, Vec3 v) {
  return v * s;
}
inline float dot(Vec3 a, Vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length(Vec3 a) {
  return std::sqrt(dot(a, a));
}
inline Vec3 normalize(Vec3 a) {
  float l = length(a);
  return l > 0 ? a * (1.0f / l) : Vec3{0, 0, 0};
}

// Double-precision 3-vector for camera maths, where float loses metres at 100 km.
struct Vec3d {
  double x = 0, y = 0, z = 0;
  Vec3d operator+(Vec3d o) const { return {x + o.x, y + o.y, z + o.z}; }
  Vec3d operator-(Vec3d o) const { return {x - o.x, y - o.y, z - o.z}; }
  Vec3d operator*(double s) const { return {x * s, y * s, z * s}; }
};
inline double dot(Vec3d a, Vec3d b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3d cross(Vec3d a, Vec3d b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline Vec3d normalize(Vec3d a) {
  double l = std::sqrt(dot(a, a));
  return l > 0 ? a * (1.0 / l) : Vec3d{0, 0, 0};
}
inline Vec3d to_d(Vec3 v) {
  return {v.x, v.y, v.z};
}
inline Vec3 to_f(Vec3d v) {
  return {float(v.x), float(v.y), float(v.z)};
}

constexpr double kPi = 3.14159265358979323846;
inline double deg2rad(double d) {
  return d * kPi / 180.0;
}
inline double rad2deg(double r) {
  return r * 180.0 / kPi;
}

template <typename T>
T lerp(T a, T b, float t) {
  return a + (b - a) * t;
}
inline float clamp01(float v) {
  return std::clamp(v, 0.0f, 1.0f);
}

}  // namespace panomap
