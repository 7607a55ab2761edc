// Ideal specular optics, written once for every ray backend: mirror reflection, Snell refraction
// and the exact Fresnel reflectance of an unpolarized dielectric interface.
#pragma once
#include <glm/glm.hpp>

#include <optional>

namespace glint {

// The mirror direction of incident direction d (pointing at the surface) about unit normal n.
glm::vec3 reflect(const glm::vec3& d, const glm::vec3& n);

// The refracted direction of unit incident d about unit normal n facing the incident side
// (dot(d, n) < 0), with eta = eta_incident / eta_transmitted (Snell: sin t = eta sin i); none under
// total internal reflection. The result is a unit vector.
std::optional<glm::vec3> refract(const glm::vec3& d, const glm::vec3& n, float eta);

// Fresnel reflectance of unpolarized light at a dielectric interface (Born and Wolf §1.5.2: the
// mean of the s and p reflectances), cosI the cosine of the incidence angle (in [0, 1]) and
// eta = eta_incident / eta_transmitted. 1 beyond the critical angle (total internal reflection).
float fresnelDielectric(float cosI, float eta);

}  // namespace glint
