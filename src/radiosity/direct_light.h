// Direct light from the scene's point, spot and directional lights onto radiosity elements: the
// first bounce of the delta lights, with visibility, read physically as the `path` backend reads
// them (docs/scene-format.md#path), so that radiosity then bounces it further.
#pragma once
#include "accel/accel_scene.h"
#include "radiosity/patches.h"
#include "shading/world_lights.h"

#include <glm/glm.hpp>

#include <vector>

namespace glint::radiosity {

// The mean irradiance (W/m², per channel) that the lights deliver to each element's front,
// averaged over `samples` stratified points of the element (fixed seeds from the element index):
//   point and spot lights: I spot(L) max(0, n·L) / d², visible when the segment to the light is free;
//   directional lights:    E max(0, n·L), visible when the ray towards the light escapes;
//   spherical lights (radius > 0): as a point light at the centre (exact for a uniform sphere wholly
//   above the surface's horizon), its visibility the share of rays to points in the cone it subtends.
// Computed in parallel on `threads` threads; the result does not depend on the count.
std::vector<glm::dvec3> directIrradiance(const accel::AccelScene& accel, const std::vector<Element>& elements,
                                         const std::vector<WorldLight>& lights, int samples, int threads);

}  // namespace glint::radiosity
