// The physical reading of a glint material for the path tracer (docs/scene-format.md#path):
// Lambertian diffuse, an energy-conserving normalized Phong lobe, an ideal mirror and an ideal
// dielectric, mixed by their albedos, plus emitted radiance. Pure functions: directions are in a
// local frame around +z (the shading normal or the mirror direction), chosen by the caller.
#pragma once
#include <glint/scene.h>

#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace glint {

// A material as the path tracer reads it: albedos per channel, each >= 0, whose sum
// diffuse + specular + reflective + transmissive is at most 1 in every channel.
struct PhysicalMaterial {
  glm::vec3 diffuse{0.0f};       // Lambertian albedo rho_d
  glm::vec3 specular{0.0f};      // normalized Phong albedo rho_s (at normal incidence)
  float shininess = 0.0f;        // the Phong exponent n
  glm::vec3 reflective{0.0f};    // ideal mirror weight
  glm::vec3 transmissive{0.0f};  // ideal dielectric weight (Fresnel splits it into reflection and refraction)
  float ior = 1.0f;
  glm::vec3 emission{0.0f};      // emitted radiance, >= 0, not clamped
  bool hasNonDelta() const;        // a lobe with a density (diffuse or Phong), which light sampling can meet
};

// Reads `m`: negative channels become 0 and, where the albedos sum to more than 1 in a channel,
// all four are scaled by 1 / (the largest channel sum). Each change appends one line to
// `warnings` (if given) in the form "material of object 'X' reflects more than it receives
// (diffuse + specular = 1.3 in red); scaled by 0.769", `what` naming the material.
PhysicalMaterial physicalMaterial(const Material& m, const std::string& what, std::vector<std::string>* warnings);

// The Lambertian BRDF rho_d / pi is constant; cosine-weighted sampling has pdf cos(theta) / pi.

// The normalized Phong lobe (n + 2) / (2 pi) cos^n(alpha), alpha the angle between the outgoing
// direction and the mirror direction; 0 where cos(alpha) <= 0. Times cos(theta) over the
// hemisphere it integrates to exactly 1 at normal incidence and to less elsewhere (Lafortune and
// Willems 1994, "Using the Modified Phong Reflectance Model for Physically Based Rendering").
float phongLobe(float cosAlpha, float n);
// The density (n + 1) / (2 pi) cos^n(alpha) over the sphere of directions (0 where cos(alpha) <= 0)
// of samplePhongLobe.
float phongLobePdf(float cosAlpha, float n);
// A direction around +z with density phongLobePdf: cos(alpha) = u.x^(1 / (n + 1)), phi = 2 pi u.y.
glm::vec3 samplePhongLobe(const glm::vec2& u, float n);

}  // namespace glint
