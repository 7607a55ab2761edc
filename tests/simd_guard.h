// The tests' bound on the fused paths (ScopedSimd, which pins a path, is lighting_batch.h's).
#pragma once
#include "shading/lighting_batch.h"

namespace glint {

// The largest difference the FMA path may show from shade() at a colour channel (each channel is
// at most 1): the fused roundings and the one division for three move a dot product or a
// normalized vector by a unit or two in the last place, 2 * 2^-24 relative (1.2e-7); x^y
// turns a relative change e of x into about y * e of the result, for the specular exponent and
// the spot exponent alike; the rest (sums of at most 1) adds no more than the exact path's 2e-6.
inline float fmaBound(float shininess, float spotExponent) { return 2e-6f + 1.2e-7f * (1.0f + shininess + spotExponent); }

}  // namespace glint
