// Scenes with many lights that carry ranges, for the light-culling tests of both backends.
#pragma once
#include <cstdint>
#include <string>

namespace glint::testing {

// A deterministic scene: a floor and a 3 x 3 grid of spheres (one of them blended with `blend`),
// lit by `lights` point and spot lights scattered over it with ranges of 0.4 to 1.6, plus a dim
// directional light without a range (in every list). `extra` is spliced into "render".
inline std::string manyLights(int lights, const std::string& shading, const std::string& extra = "", bool blend = false,
                       const std::string& material = R"({"ambient": [0.3, 0.3, 0.3], "diffuse": [0.7, 0.7, 0.7], "specular": [0.5, 0.5, 0.5], "shininess": 24})") {
  std::uint32_t state = 12345u;
  auto next = [&]() {  // LCG, [0, 1)
    state = state * 1664525u + 1013904223u;
    return double(state >> 8) / double(1u << 24);
  };
  std::string ls = R"({"position": [0.3, 1, 0.5, 0], "frame": "world", "diffuse": [0.1, 0.1, 0.1], "specular": [0, 0, 0]})";
  for (int i = 0; i < lights; ++i) {
    const double x = -3.2 + 6.4 * next(), y = 0.1 + 1.4 * next(), z = -3.2 + 6.4 * next();
    const double range = 0.4 + 1.2 * next();
    const double r = 0.3 + 0.7 * next(), g = 0.3 + 0.7 * next(), b = 0.3 + 0.7 * next();
    ls += R"(, {"position": [)" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) +
          R"(, 1], "frame": "world", "range": )" + std::to_string(range) + R"(, "ambient": [0.02, 0.02, 0.02], "diffuse": [)" +
          std::to_string(r) + ", " + std::to_string(g) + ", " + std::to_string(b) + R"(], "specular": [0.6, 0.6, 0.6])";
    if (i % 5 == 1) ls += R"(, "attenuation": [1, 0.5, 0.8])";
    if (i % 7 == 3) ls += R"(, "spot_direction": [0.2, -1, 0.1], "spot_cutoff": 50, "spot_exponent": 4)";
    ls += "}";
  }
  std::string objects = R"({"name": "floor", "material": "m", "shape": {"type": "plane", "size": [8, 8], "segments": 16}, "transform": [{"rotate": [-90, 1, 0, 0]}]})";
  for (int i = 0; i < 9; ++i) {
    const int gx = i % 3 - 1, gz = i / 3 - 1;
    objects += R"(, {"name": "ball)" + std::to_string(i) + R"(", "material": )" +
               (blend && i == 4 ? std::string(R"({"diffuse": [0.2, 0.4, 0.9, 0.5], "alpha_mode": "blend"})") : std::string("\"m\"")) +
               R"(, "shape": {"type": "sphere", "center": [)" + std::to_string(2.0 * gx) + ", 0.6, " + std::to_string(2.0 * gz) +
               R"(], "radius": 0.6, "subdivisions": 3}})";
  }
  return R"({"image": {"width": 256, "height": 192, "background": [0.05, 0.05, 0.1]},
    "camera": {"eye": [0, 5, 6.5], "center": [0, 0, 0], "fovy": 50},
    "render": {"shading": ")" + shading + "\"" + extra + R"(},
    "light_model": {"ambient": [0.05, 0.05, 0.05]},
    "materials": {"m": )" + material + R"(},
    "lights": [)" + ls + R"(],
    "objects": [)" + objects + "]}";
}

}  // namespace glint::testing
