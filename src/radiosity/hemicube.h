// Form factors by the hemicube (Cohen and Greenberg 1985, "The Hemi-Cube: A Radiosity Solution for
// Complex Environments"): from an element's centroid, every element is drawn into the five faces
// of a half cube over its normal with the software rasterizer as an item buffer, and each pixel
// adds its delta form factor to the element it shows. The estimate treats element i as a point:
// it is good where i is small relative to its distance from j (mesh finely near shared edges).
#pragma once
#include "accel/accel_scene.h"
#include "radiosity/form_factors.h"
#include "radiosity/patches.h"

#include <glint/scene.h>

#include <cstdint>
#include <functional>
#include <vector>

namespace glint::radiosity {

struct HemicubeOptions {
  int resolution = 128;    // pixels per side of the full top face; even, the side faces are half as high
  bool reciprocal = true;  // as FormFactorOptions::reciprocal: A_i F_ij and A_j F_ji replaced by their mean
};

// What every row shares, built once: the elements as one mesh (element k's triangles are items of
// element k), the delta form factors of the faces, and the bounds that place the far plane. Read-only after
// construction, so any number of threads may compute rows from it at once. Throws glint::Error when
// the resolution is not an even number from 2 to 8192.
class HemicubeContext {
public:
  HemicubeContext(const accel::AccelScene& accel, const PatchMesh& mesh, const HemicubeOptions& options);

  const std::vector<Element>& elements() const { return *elements_; }
  int resolution() const { return resolution_; }
  // Delta form factors, row-major with row 0 the top of the image: the top face (resolution²) and
  // the upper half of a side face (resolution/2 rows of resolution); they sum to ~1 over the top and
  // four sides (sumOfWeights(), short of 1 by the midpoint rule's error, O(1/resolution²)).
  const std::vector<double>& topWeights() const { return top_; }
  const std::vector<double>& sideWeights() const { return side_; }
  double sumOfWeights() const;

private:
  friend void hemicubeRow(const HemicubeContext& context, std::uint32_t i, std::vector<double>& row);
  const std::vector<Element>* elements_;
  int resolution_;
  std::vector<double> top_, side_;
  Scene scene_;                                 // the elements as one mesh: what the item buffer draws
  std::vector<std::uint32_t> triangleElement_;  // the element of each of its triangles
  glm::dvec3 boundsMin_, boundsMax_;            // the scene's and the elements' bounds
};

// Row i of the form factor matrix, F_ij for every j, from element i's centroid; row is resized to
// the element count. Deterministic: a function of (context, i) alone.
void hemicubeRow(const HemicubeContext& context, std::uint32_t i, std::vector<double>& row);

// The dense matrix of every element's hemicube row (the elements of `mesh`; `accel` gives the
// scene's bounds), rows computed in parallel on `threads` threads (0: all), then made reciprocal
// if asked, exactly as computeFormFactors; the result does not depend on the thread count.
// progress: called from worker threads with the share of rows done; may be empty.
FormFactorMatrix computeHemicubeFormFactors(const accel::AccelScene& accel, const PatchMesh& mesh,
                                            const HemicubeOptions& options, int threads,
                                            const std::function<void(double)>& progress = {});

}  // namespace glint::radiosity
