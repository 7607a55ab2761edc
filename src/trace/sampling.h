// Random numbers and sample patterns for the ray tracers. Every pixel owns its generator, seeded
// from the pixel's coordinates, so an image does not depend on which thread renders which pixel.
#pragma once
#include <glm/glm.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>
#include <vector>

namespace glint::trace {

// A 64-bit mix (Steele, Lea and Flood's SplitMix64 finalizer) for seeds.
inline std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// PCG32 (O'Neill 2014, "PCG: A Family of Simple Fast Space-Efficient Statistically Good
// Algorithms for Random Number Generation"): 64-bit LCG state, xorshift-rotate output.
class Rng {
public:
  explicit Rng(std::uint64_t seed, std::uint64_t stream = 0x5851f42d4c957f2dull) {
    inc_ = (stream << 1u) | 1u;
    next();
    state_ += mix64(seed);
    next();
  }
  std::uint32_t next() {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ull + inc_;
    const std::uint32_t xorshifted = std::uint32_t(((old >> 18u) ^ old) >> 27u);
    const std::uint32_t rot = std::uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }
  // Uniform in [0, 1): 24 random bits, so the largest value is 1 - 2^-24.
  float uniform() { return float(next() >> 8) * (1.0f / 16777216.0f); }
  // Uniform integer in [0, n).
  std::uint32_t below(std::uint32_t n) { return std::uint32_t((std::uint64_t(next()) * n) >> 32); }

private:
  std::uint64_t state_ = 0, inc_ = 0;
};

// The generator of pixel (x, y) of a render, for the given purpose (one per backend).
inline Rng pixelRng(int x, int y, std::uint64_t purpose) {
  return Rng(mix64((std::uint64_t(std::uint32_t(y)) << 32) | std::uint32_t(x)) ^ purpose);
}

// n stratified 2D points in [0,1)^2: N-rooks (Latin hypercube) sampling, one point in each of the
// n columns and each of the n rows, columns shuffled, each jittered within its cell (Shirley 1991).
// `perm` is scratch space.
inline void nRooks(int n, Rng& rng, std::vector<glm::vec2>& out, std::vector<int>& perm) {
  out.resize(std::size_t(n));
  perm.resize(std::size_t(n));
  for (int i = 0; i < n; ++i) perm[std::size_t(i)] = i;
  for (int i = n - 1; i > 0; --i) std::swap(perm[std::size_t(i)], perm[rng.below(std::uint32_t(i + 1))]);
  const float inv = 1.0f / float(n);
  for (int i = 0; i < n; ++i) {
    const float u = (float(perm[std::size_t(i)]) + rng.uniform()) * inv;
    const float v = (float(i) + rng.uniform()) * inv;
    out[std::size_t(i)] = {std::fmin(u, 0x1.fffffep-1f), std::fmin(v, 0x1.fffffep-1f)};
  }
}

// An orthonormal basis around unit n (Duff et al. 2017, "Building an Orthonormal Basis, Revisited").
inline void basis(const glm::vec3& n, glm::vec3& t, glm::vec3& b) {
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z);
  const float c = n.x * n.y * a;
  t = glm::vec3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
  b = glm::vec3(c, sign + n.y * n.y * a, -n.y);
}

// A direction in the cone of half-angle acos(cosMax) around +z, uniform in solid angle.
inline glm::vec3 sampleCone(const glm::vec2& u, float cosMax) {
  const float cosTheta = 1.0f - u.x * (1.0f - cosMax);
  const float sinTheta = std::sqrt(std::fmax(0.0f, 1.0f - cosTheta * cosTheta));
  const float phi = 2.0f * std::numbers::pi_v<float> * u.y;
  return {sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta};
}

// A direction on the unit sphere, uniform.
inline glm::vec3 sampleSphere(const glm::vec2& u) {
  const float z = 1.0f - 2.0f * u.x;
  const float r = std::sqrt(std::fmax(0.0f, 1.0f - z * z));
  const float phi = 2.0f * std::numbers::pi_v<float> * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// A direction around +z with density cos(theta) / pi (Malley's method: a uniform disk lifted).
inline glm::vec3 sampleCosineHemisphere(const glm::vec2& u) {
  const float r = std::sqrt(u.x);
  const float phi = 2.0f * std::numbers::pi_v<float> * u.y;
  const float x = r * std::cos(phi), y = r * std::sin(phi);
  return {x, y, std::sqrt(std::fmax(0.0f, 1.0f - x * x - y * y))};
}

}  // namespace glint::trace
