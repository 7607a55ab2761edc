#include "radiosity/hemicube.h"

#include "core/parallel.h"

#include <glint/error.h>
#include <glint/raster.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

namespace glint::radiosity {

namespace {

// The hemicube of an element has unit half-width: the top face is the square z = 1, |x|, |y| <= 1
// of the element's frame (x, y tangent, z along the normal), a side face the half square at unit
// distance along a tangent, 0 <= z <= 1. A pixel of area ΔA at p on a face is seen from the centre
// under cos θ_i = z/r (the element's normal) and cos θ_p = 1/r (the face's normal, p at unit
// distance along it), r = |p|, so ΔF = cos θ_i cos θ_p ΔA / (π r²) (Cohen and Greenberg 1985):
//   top, p = (x, y, 1):             ΔF = ΔA / (π (x² + y² + 1)²)
//   side, p = (1, y, z) (rotated):  ΔF = z ΔA / (π (y² + z² + 1)²)
// each evaluated at the pixel's centre (the midpoint rule), ΔA = (2 / resolution)².
double topDelta(double x, double y, double dA) {
  const double q = x * x + y * y + 1.0;
  return dA / (std::numbers::pi * q * q);
}
double sideDelta(double y, double z, double dA) {
  const double q = y * y + z * z + 1.0;
  return z * dA / (std::numbers::pi * q * q);
}

// The centre of pixel k of n across [-1, 1].
double pixelCentre(int k, int n) { return -1.0 + (2.0 * k + 1.0) / n; }

// A unit tangent of n, chosen from n alone so that a row does not depend on anything else.
glm::dvec3 tangentOf(const glm::dvec3& n) {
  const glm::dvec3 a = std::fabs(n.x) < 0.5 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  return glm::normalize(glm::cross(n, a));
}

}  // namespace

HemicubeContext::HemicubeContext(const accel::AccelScene& accel, const PatchMesh& mesh, const HemicubeOptions& options)
    : elements_(&mesh.elements), resolution_(options.resolution) {
  const int n = resolution_;
  if (n < 2 || n > 8192 || n % 2 != 0)
    throw Error("", "", "the hemicube resolution must be an even number from 2 to 8192, not " + std::to_string(n));
  // Delta form factors: the top face in image rows, then the upper half of a side face, whose
  // image row py (top down) is at height z = 1 - (2 py + 1) / n.
  const double dA = 4.0 / (double(n) * double(n));
  top_.resize(std::size_t(n) * std::size_t(n));
  for (int py = 0; py < n; ++py)
    for (int px = 0; px < n; ++px)
      top_[std::size_t(py) * std::size_t(n) + std::size_t(px)] = topDelta(pixelCentre(px, n), pixelCentre(py, n), dA);
  side_.resize(std::size_t(n / 2) * std::size_t(n));
  for (int py = 0; py < n / 2; ++py)
    for (int px = 0; px < n; ++px)
      side_[std::size_t(py) * std::size_t(n) + std::size_t(px)] = sideDelta(pixelCentre(px, n), -pixelCentre(py, n), dA);

  // The elements as one mesh, each with its own vertices (copies of the shared ones, so abutting
  // elements meet exactly and the fill rule leaves no cracks between them); a quad is two triangles.
  auto itemMesh = std::make_shared<Mesh>();
  boundsMin_ = glm::dvec3(accel.boundsMin());
  boundsMax_ = glm::dvec3(accel.boundsMax());
  for (std::size_t k = 0; k < mesh.elements.size(); ++k) {
    const Element& e = mesh.elements[k];
    const std::uint32_t base = std::uint32_t(itemMesh->positions.size());
    for (int v = 0; v < e.vertexCount; ++v) {
      itemMesh->positions.push_back(e.vertices[std::size_t(v)]);
      itemMesh->normals.push_back(e.normal);
      boundsMin_ = glm::min(boundsMin_, glm::dvec3(e.vertices[std::size_t(v)]));
      boundsMax_ = glm::max(boundsMax_, glm::dvec3(e.vertices[std::size_t(v)]));
    }
    for (int t = 0; t + 2 < e.vertexCount; ++t) {
      itemMesh->indices.insert(itemMesh->indices.end(), {base, base + std::uint32_t(t + 1), base + std::uint32_t(t + 2)});
      triangleElement_.push_back(std::uint32_t(k));
    }
  }
  // Phong objects skip the vertex stage's lighting; no culling, so that an element's back face
  // still hides what lies behind it (hemicubeRow gives such pixels to nobody).
  Object o;
  o.name = "elements";
  o.mesh = std::move(itemMesh);
  o.shading = Shading::Phong;
  scene_.objects.push_back(std::move(o));
  scene_.render.cull = Cull::None;
  scene_.render.raster.threads = 1;
}

double HemicubeContext::sumOfWeights() const {
  double top = 0.0, side = 0.0;
  for (double w : top_) top += w;
  for (double w : side_) side += w;
  return top + 4.0 * side;
}

void hemicubeRow(const HemicubeContext& context, std::uint32_t i, std::vector<double>& row) {
  const std::vector<Element>& elements = context.elements();
  const Element& ei = elements[i];
  row.assign(elements.size(), 0.0);
  const int n = context.resolution();

  // The element's frame, and the eye a little in front of its centroid: its own plane (and that
  // of coplanar neighbours) then falls just below the side faces' horizon instead of through it.
  const glm::dvec3 normal = glm::normalize(glm::dvec3(ei.normal));
  const glm::dvec3 t1 = tangentOf(normal), t2 = glm::cross(normal, t1);
  const double size = std::sqrt(std::max(ei.area, 0.0));
  const glm::dvec3 eye = glm::dvec3(ei.centroid) + 1e-3 * size * normal;
  // Near: well inside the element's own size, so nothing a neighbour shows is clipped away, yet
  // not so small that the float depth buffer loses the scene's far end. Far: past every corner of
  // the scene's bounds.
  const glm::dvec3 lo = context.boundsMin_, hi = context.boundsMax_;
  double reach = 0.0;
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 corner((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
    reach = std::max(reach, glm::length(corner - eye));
  }
  const double near = std::max(1e-2 * size, 1e-6 * reach);
  const double far = 1.01 * reach + 2.0 * near;

  // Which elements face the eye: a planar element is seen from one side in every pixel. A back
  // face is opaque (it is drawn and hides what is behind it) but exchanges nothing: elements
  // emit and receive on their front side only.
  std::vector<char> front(elements.size());
  for (std::size_t j = 0; j < elements.size(); ++j)
    front[j] = j != i && glm::dot(glm::dvec3(elements[j].normal), eye - glm::dvec3(elements[j].centroid)) > 0.0;

  const std::vector<std::uint32_t>& triangleElement = context.triangleElement_;
  std::vector<std::uint32_t> items;
  // Each face: a 90° square view from the eye. A side face is drawn whole, its upper half (the
  // image rows above its horizon, up being the normal) read back; the rasterizer's views are
  // symmetric frusta, so the lower half is the price of using it unchanged.
  auto face = [&](const glm::dvec3& direction, const glm::dvec3& up, const std::vector<double>& weights, int rows) {
    View view;
    view.width = n;
    view.height = n;
    view.camera.eye = glm::vec3(eye);
    view.camera.center = glm::vec3(eye + direction);
    view.camera.up = glm::vec3(up);
    view.camera.fovy = 90.0f;
    view.camera.aspect = 1.0f;
    view.camera.near = float(near);
    view.camera.far = float(far);
    RasterOptions single;
    single.threads = 1;
    RasterRenderer renderer(context.scene_, view, single);
    renderer.renderItems(items);
    for (std::size_t p = 0; p < std::size_t(rows) * std::size_t(n); ++p) {
      if (items[p] == RasterRenderer::kNoItem) continue;
      const std::uint32_t j = triangleElement[items[p]];
      if (front[j]) row[j] += weights[p];
    }
  };
  face(normal, t1, context.topWeights(), n);
  face(t1, normal, context.sideWeights(), n / 2);
  face(t2, normal, context.sideWeights(), n / 2);
  face(-t1, normal, context.sideWeights(), n / 2);
  face(-t2, normal, context.sideWeights(), n / 2);
}

FormFactorMatrix computeHemicubeFormFactors(const accel::AccelScene& accel, const PatchMesh& mesh,
                                            const HemicubeOptions& options, int threads, const std::function<void(double)>& progress) {
  const HemicubeContext context(accel, mesh, options);
  FormFactorMatrix f;
  f.size = mesh.elements.size();
  f.values.assign(f.size * f.size, 0.0);
  // A row is a function of its index alone, so which thread computes it does not matter.
  std::atomic<std::size_t> done{0};
  parallelFor(int(f.size), resolveThreadCount(threads), [&](int i, int) {
    std::vector<double> row;
    hemicubeRow(context, std::uint32_t(i), row);
    std::copy(row.begin(), row.end(), f.values.begin() + std::ptrdiff_t(std::size_t(i) * f.size));
    if (progress) progress(double(done.fetch_add(1) + 1) / double(f.size));
  });
  if (options.reciprocal) makeReciprocal(f, mesh.elements);
  return f;
}

}  // namespace glint::radiosity
