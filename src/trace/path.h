// The path tracer's internal switches, for the tests and the benchmark: which estimator combines
// the two ways of finding area lights, and how next-event estimation picks a light. Every
// combination is unbiased; they differ only in noise.
#pragma once
#include "trace/path_lights.h"

#include <cstdint>

namespace glint::trace {

enum class PathStrategy {
  Mis,         // light and BSDF sampling weighted by the power heuristic (the renderer's)
  LightsOnly,  // area lights found by light sampling only (BSDF rays that hit them count 0)
  BsdfOnly,    // area lights found by BSDF sampling only (delta lights still by light sampling)
};

struct PathTuning {
  PathStrategy strategy = PathStrategy::Mis;
  LightSelection lightSelection = LightSelection::Power;
  std::uint64_t seed = 0;  // another value: other random numbers (an independent render)
};

}  // namespace glint::trace
