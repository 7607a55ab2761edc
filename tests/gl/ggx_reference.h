// The metallic-roughness model written out in double precision from the formulas
// (Cook-Torrance: GGX D, Smith-Schlick G with k = (r + 1)^2 / 8, Schlick F with F0 = mix(0.04, C,
// m), diffuse (1 - F)(1 - m) C / pi), independently of src/shading, for hand-checked pixels.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>

namespace glint::gltest {

using D3 = std::array<double, 3>;

inline D3 normalize(D3 v) {
  const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / l, v[1] / l, v[2] / l};
}
inline double dot(const D3& a, const D3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// The metallic-roughness model for one light of radiance E from direction l (unit), at a
// surface with unit normal n seen along unit v, plus the constant ambient a * C * ao.
inline D3 ggxReference(D3 n, D3 v, D3 l, D3 e, D3 c, double metallic, double roughness, double ambient, double ao) {
  const double pi = 3.14159265358979323846;
  const double r = std::max(roughness, 0.045), a = r * r, a2 = a * a, k = (r + 1) * (r + 1) / 8;
  D3 h = normalize({v[0] + l[0], v[1] + l[1], v[2] + l[2]});
  const double nl = dot(n, l), nv = std::max(dot(n, v), 0.0), nh = std::max(dot(n, h), 0.0), hv = std::max(dot(h, v), 0.0);
  D3 out;
  for (int i = 0; i < 3; ++i) {
    out[std::size_t(i)] = ambient * c[std::size_t(i)] * ao;
    if (!(nl > 0)) continue;
    const double q = nh * nh * (a2 - 1) + 1;
    const double d = a2 / (pi * q * q);
    const double g = nv / (nv * (1 - k) + k) * (nl / (nl * (1 - k) + k));
    const double f0 = 0.04 * (1 - metallic) + c[std::size_t(i)] * metallic;
    const double f = f0 + (1 - f0) * std::pow(1 - hv, 5);
    const double spec = d * g * f / (4 * nv * nl + 1e-4);
    const double diff = (1 - f) * (1 - metallic) * c[std::size_t(i)] / pi;
    out[std::size_t(i)] += (diff + spec) * e[std::size_t(i)] * nl;
  }
  return out;
}

// sRGB (IEC 61966-2-1) both ways, in double.
inline double srgbDecode(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
inline double srgbEncode(double c) { return c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1 / 2.4) - 0.055; }

}  // namespace glint::gltest
