// The hemicube (Cohen and Greenberg 1985) against the closed forms of form-factors.md and against
// Lambert's exact point-to-polygon formula. Two errors add up in a surface's form factor: the
// hemicube's own (pixels: aliasing and the midpoint rule over the faces), and treating each
// receiving element as its centroid. The "centroid rule" below is the second alone: the exact
// point form factor from every centroid, area-weighted, so the first is hemicube minus it.
#include "radiosity/hemicube.h"

#include "radiosity/form_factors.h"
#include "radiosity/radiosity_scenes.h"

#include "accel/accel_scene.h"

#include <glint/error.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

namespace glint {
namespace {

using radiosity::HemicubeContext;
using radiosity::HemicubeOptions;
using radiosity::pointToPolygonFormFactor;
using testing::Pair;
using testing::quadObject;

// F from object 0 to object 1 by the hemicube rows of object 0's elements (not made reciprocal):
// (1/A_0) Σ_i A_i Σ_{j on 1} F_ij; and the centroid rule for the same elements.
struct SurfaceEstimate {
  double hemicube = 0.0, centroidRule = 0.0;
  std::size_t elements = 0;
};

SurfaceEstimate hemicubeSurface(const Pair& pair, double patchSize, int resolution) {
  const accel::AccelScene accel(pair.scene);
  const radiosity::PatchMesh mesh = radiosity::meshPatches(accel, patchSize);
  const HemicubeContext context(accel, mesh, HemicubeOptions{resolution, false});
  SurfaceEstimate s;
  s.elements = mesh.elements.size();
  double area = 0.0;
  std::vector<double> row;
  for (std::size_t i = 0; i < mesh.elements.size(); ++i) {
    const radiosity::Element& e = mesh.elements[i];
    if (e.object != 0) continue;
    area += e.area;
    radiosity::hemicubeRow(context, std::uint32_t(i), row);
    for (std::size_t j = 0; j < mesh.elements.size(); ++j)
      if (mesh.elements[j].object == 1) s.hemicube += e.area * row[j];
    s.centroidRule += e.area * pointToPolygonFormFactor(glm::dvec3(e.centroid), glm::dvec3(e.normal), pair.surface2);
  }
  s.hemicube /= area;
  s.centroidRule /= area;
  return s;
}

TEST(HemicubeWeights, DeltaFormFactorsSumToOne) {
  // The midpoint rule over the faces: short of 1 by O(1 / resolution²).
  Scene empty;
  const accel::AccelScene accel(empty);
  const radiosity::PatchMesh mesh;
  for (int n : {2, 8, 32, 128, 512}) {
    const double excess = HemicubeContext(accel, mesh, {n, true}).sumOfWeights() - 1.0;
    std::printf("resolution %d: sum of delta form factors - 1 = %.4e (x n^2: %.4f)\n", n, excess, excess * n * n);
    // Measured: the sum exceeds 1 by 0.542 / n^2 from n = 32 on (0.548 at 8, 0.527 at 2).
    if (n >= 8) {
      EXPECT_NEAR(excess * n * n, 0.542, 0.01) << n;
    }
  }
}

TEST(HemicubeWeights, ResolutionMustBeEven) {
  Scene empty;
  const accel::AccelScene accel(empty);
  const radiosity::PatchMesh mesh;
  for (int n : {0, -4, 3, 127, 16384}) EXPECT_THROW(HemicubeContext(accel, mesh, {n, true}), Error) << n;
}

TEST(HemicubeClosedForms, ParallelPerpendicularAndDiscs) {
  const struct {
    Pair pair;
    double patchSize;
    double bound;  // relative error against the closed form: the measured one and a margin
    const char* name;
  } cases[] = {{testing::parallelPair(1, 1, 1), 0.1, 0.001, "parallel unit squares at 1"},         // measured 0.055%
               {testing::parallelPair(2, 1, 0.5), 0.1, 0.0025, "parallel 2x1 at 0.5"},              // 0.142%
               {testing::perpendicularPair(1, 1, 1), 0.1, 0.001, "perpendicular 1,1,1"},            // 0.032%
               {testing::discPair(), 0.25, 0.002, "discs 1, 0.5 at 1"}};                            // 0.129%
  for (const auto& c : cases) {
    const SurfaceEstimate s = hemicubeSurface(c.pair, c.patchSize, 128);
    const double error = s.hemicube / c.pair.exact - 1, centroid = s.centroidRule / c.pair.exact - 1;
    std::printf("%s (%zu elements, 128): hemicube %.6f vs %.6f (%+.3f%%); centroid rule %+.3f%%\n", c.name, s.elements,
                s.hemicube, c.pair.exact, 100 * error, 100 * centroid);
    EXPECT_LT(std::fabs(error), c.bound) << c.name;
  }
}

TEST(HemicubePointLike, SmallPatchAgainstLambert) {
  // A 0.01 x 0.01 receiver at the origin facing +z, and a source quad in front of it: the hemicube
  // row sums to the exact point-to-polygon form factor of the source. Where a source's edges
  // run along the pixel rows (the side faces here) the pixels they cut make an O(1/resolution)
  // error that depends on where the edge falls, so it need not shrink from 128 to 512.
  const struct {
    glm::vec3 p0, e1, e2;
    double bound;  // at 512: measured 3.2e-6, 1.4e-3, 5.5e-3, and a margin
  } sources[] = {{{-1, -1, 1}, {0, 2, 0}, {2, 0, 0}, 1e-5},                   // overhead: the top face exactly
                 {{0.2f, -0.5f, 0.975f}, {0, 1, 0}, {0.6f, 0, -0.35f}, 3e-3},  // off-axis, tilted by 30°
                 {{2, -1, 0.05f}, {0, 0, 1}, {0, 2, 0}, 1e-2}};               // low, near the horizon
  for (const auto& src : sources) {
    Scene scene;
    scene.objects.push_back(quadObject({-0.005f, -0.005f, 0}, {0.01f, 0, 0}, {0, 0.01f, 0}));
    scene.objects.push_back(quadObject(src.p0, src.e1, src.e2));
    const accel::AccelScene accel(scene);
    const radiosity::PatchMesh mesh = radiosity::meshPatches(accel, 10.0);  // two triangles each
    ASSERT_EQ(mesh.elements.size(), 4u);
    ASSERT_GT(glm::dot(glm::cross(src.e1, src.e2), -src.p0), 0.0f);  // the source faces the receiver
    const glm::dvec3 p0(src.p0), e1(src.e1), e2(src.e2);
    const std::vector<double> errors = [&] {
      std::vector<double> out;
      for (int n : {32, 128, 512}) {
        const HemicubeContext context(accel, mesh, {n, false});
        std::vector<double> row;
        radiosity::hemicubeRow(context, 0, row);
        const radiosity::Element& e = mesh.elements[0];
        const double exact = pointToPolygonFormFactor(glm::dvec3(e.centroid), glm::dvec3(e.normal), {p0, p0 + e1, p0 + e1 + e2, p0 + e2});
        EXPECT_EQ(row[0], 0.0);
        EXPECT_EQ(row[1], 0.0);  // coplanar neighbour
        out.push_back(std::fabs((row[2] + row[3]) / exact - 1));
        std::printf("point-like, resolution %d: %.6f vs %.6f (%.2e)\n", n, row[2] + row[3], exact, out.back());
      }
      return out;
    }();
    EXPECT_LT(errors[2], errors[0]);
    EXPECT_LT(errors[2], src.bound);
  }
}

TEST(HemicubePointLike, QuadElementsAreTwoTrianglesOfOneElement) {
  // Elements made directly as quads (not by meshPatches), outside the (empty) scene's bounds.
  Scene empty;
  const accel::AccelScene accel(empty);
  radiosity::PatchMesh mesh;
  mesh.elements.push_back(radiosity::makeElement({{-0.005f, -0.005f, 0}, {0.005f, -0.005f, 0}, {0.005f, 0.005f, 0}, {-0.005f, 0.005f, 0}}));
  mesh.elements.push_back(radiosity::makeElement({{-3, -1, 2}, {-3, 3, 2}, {1, 3, 2}, {1, -1, 2}}));  // facing down
  ASSERT_EQ(mesh.elements[1].vertexCount, 4);
  const HemicubeContext context(accel, mesh, {512, false});
  std::vector<double> row;
  radiosity::hemicubeRow(context, 0, row);
  const double exact = pointToPolygonFormFactor({0, 0, 0}, {0, 0, 1}, {{-3, -1, 2}, {-3, 3, 2}, {1, 3, 2}, {1, -1, 2}});
  std::printf("quad elements, 512: %.6f vs %.6f\n", row[1], exact);
  EXPECT_EQ(row[0], 0.0);
  EXPECT_NEAR(row[1] / exact, 1.0, 1e-3);
}

TEST(HemicubeResolution, ErrorShrinks) {
  // The hemicube's own error (against the centroid rule) and the total (against the closed form)
  // at 32, 128 and 512 pixels.
  const Pair pair = testing::parallelPair(1, 1, 1);
  std::vector<double> own, total;
  for (int n : {32, 128, 512}) {
    const SurfaceEstimate s = hemicubeSurface(pair, 0.25, n);
    own.push_back(std::fabs(s.hemicube / s.centroidRule - 1));
    total.push_back(std::fabs(s.hemicube / pair.exact - 1));
    std::printf("parallel squares, %zu elements, resolution %d: %.6f; against the centroid rule %.2e, closed form %.2e\n",
                s.elements, n, s.hemicube, own.back(), total.back());
  }
  EXPECT_LT(own[1], own[0]);
  EXPECT_LT(own[2], own[1]);
  // Measured at 512: 5.0e-4 and 2.3e-3 (the centroid rule's own error at this patch size).
  EXPECT_LT(own[2], 1e-3);
  EXPECT_LT(total[2], 3.5e-3);
}

TEST(HemicubeClosedBox, RowsSumToOne) {
  // A unit cube's six faces, facing inwards: every direction from every element ends on the box.
  Scene scene;
  scene.objects.push_back(quadObject({0, 0, 0}, {1, 0, 0}, {0, 1, 0}));  // floor, facing +z
  scene.objects.push_back(quadObject({0, 0, 1}, {0, 1, 0}, {1, 0, 0}));  // ceiling, facing -z
  scene.objects.push_back(quadObject({0, 0, 0}, {0, 0, 1}, {1, 0, 0}));  // y = 0, facing +y
  scene.objects.push_back(quadObject({0, 1, 0}, {1, 0, 0}, {0, 0, 1}));  // y = 1, facing -y
  scene.objects.push_back(quadObject({0, 0, 0}, {0, 1, 0}, {0, 0, 1}));  // x = 0, facing +x
  scene.objects.push_back(quadObject({1, 0, 0}, {0, 0, 1}, {0, 1, 0}));  // x = 1, facing -x
  for (const Object& o : scene.objects) {  // every face's normal points into the box
    const glm::vec3 n = glm::cross(o.mesh->positions[1] - o.mesh->positions[0], o.mesh->positions[3] - o.mesh->positions[0]);
    ASSERT_GT(glm::dot(n, glm::vec3(0.5f) - o.mesh->positions[0]), 0.0f);
  }
  const accel::AccelScene accel(scene);
  const radiosity::PatchMesh mesh = radiosity::meshPatches(accel, 0.3);
  const HemicubeContext context(accel, mesh, {128, false});
  const double weights = context.sumOfWeights();
  double worst = 0.0, mean = 0.0, worstToWeights = 0.0;
  std::vector<double> row;
  for (std::size_t i = 0; i < mesh.elements.size(); ++i) {
    radiosity::hemicubeRow(context, std::uint32_t(i), row);
    double sum = 0.0;
    for (double f : row) sum += f;
    worst = std::max(worst, std::fabs(sum - 1));
    worstToWeights = std::max(worstToWeights, std::fabs(sum - weights));
    mean += std::fabs(sum - 1) / double(mesh.elements.size());
  }
  std::printf("closed box, %zu elements, 128: |row sum - 1| mean %.2e, worst %.2e; worst against the weights' sum %.2e\n",
              mesh.elements.size(), mean, worst, worstToWeights);
  EXPECT_LT(worst, 1e-4);
  // No pixel escapes through the box's edges, nor falls on a back face.
  EXPECT_LT(worstToWeights, 1e-12);
}

TEST(HemicubeBackFaces, AnElementSeenFromBehindBlocksButExchangesNothing) {
  // A small receiver under a 2 x 2 source at height 1, and between them a 0.5 x 0.5 square at 0.5:
  // the blocker hides the source's central 1 x 1 (the same solid angle), whichever way it faces.
  const std::vector<glm::dvec3> source{{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}};
  const std::vector<glm::dvec3> blocker{{-0.25, -0.25, 0.5}, {0.25, -0.25, 0.5}, {0.25, 0.25, 0.5}, {-0.25, 0.25, 0.5}};
  for (bool facingReceiver : {true, false}) {
    Scene scene;
    scene.objects.push_back(quadObject({-0.005f, -0.005f, 0}, {0.01f, 0, 0}, {0, 0.01f, 0}));
    scene.objects.push_back(quadObject({-1, -1, 1}, {0, 2, 0}, {2, 0, 0}));
    if (facingReceiver) scene.objects.push_back(quadObject({-0.25f, -0.25f, 0.5f}, {0, 0.5f, 0}, {0.5f, 0, 0}));
    else scene.objects.push_back(quadObject({-0.25f, -0.25f, 0.5f}, {0.5f, 0, 0}, {0, 0.5f, 0}));
    const accel::AccelScene accel(scene);
    const radiosity::PatchMesh mesh = radiosity::meshPatches(accel, 10.0);
    ASSERT_EQ(mesh.elements.size(), 6u);
    const HemicubeContext context(accel, mesh, {512, false});
    std::vector<double> row;
    radiosity::hemicubeRow(context, 0, row);
    const glm::dvec3 c(mesh.elements[0].centroid), n(0, 0, 1);
    const double hidden = pointToPolygonFormFactor(c, n, blocker);
    const double toSource = row[2] + row[3], toBlocker = row[4] + row[5];
    std::printf("blocker %s: source %.6f vs %.6f, blocker %.6f\n", facingReceiver ? "facing" : "turned away", toSource,
                pointToPolygonFormFactor(c, n, source) - hidden, toBlocker);
    EXPECT_NEAR(toSource, pointToPolygonFormFactor(c, n, source) - hidden, 2e-4);
    if (facingReceiver) EXPECT_NEAR(toBlocker, hidden, 2e-4);
    else EXPECT_EQ(toBlocker, 0.0);
  }
}

TEST(HemicubeMatrix, ThreadCountAndReciprocity) {
  const Pair pair = testing::perpendicularPair(2, 1, 0.5);
  const accel::AccelScene accel(pair.scene);
  const radiosity::PatchMesh mesh = radiosity::meshPatches(accel, 0.4);
  radiosity::FormFactorMatrix single[2];
  for (bool reciprocal : {false, true}) {
    const radiosity::FormFactorMatrix one = radiosity::computeHemicubeFormFactors(accel, mesh, {64, reciprocal}, 1);
    ASSERT_EQ(one.size, mesh.elements.size());
    for (int threads : {2, 3, 0}) {
      const radiosity::FormFactorMatrix f = radiosity::computeHemicubeFormFactors(accel, mesh, {64, reciprocal}, threads);
      EXPECT_EQ(f.values, one.values) << threads;  // bit for bit
    }
    single[reciprocal] = one;
  }
  // The rows are hemicubeRow's, and the reciprocal matrix is those rows through makeReciprocal.
  const HemicubeContext context(accel, mesh, {64, false});
  std::vector<double> row;
  for (std::uint32_t i = 0; i < single[0].size; ++i) {
    radiosity::hemicubeRow(context, i, row);
    for (std::size_t j = 0; j < row.size(); ++j) EXPECT_EQ(single[0](i, j), row[j]) << i << "," << j;
  }
  radiosity::FormFactorMatrix made = single[0];
  radiosity::makeReciprocal(made, mesh.elements);
  EXPECT_EQ(made.values, single[1].values);
  for (std::size_t i = 0; i < made.size; ++i)
    for (std::size_t j = 0; j < made.size; ++j)
      EXPECT_NEAR(mesh.elements[i].area * made(i, j), mesh.elements[j].area * made(j, i), 1e-15);
}

}  // namespace
}  // namespace glint
