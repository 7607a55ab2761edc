// The order the triangle backends submit a scene in (scene.h drawOrder): opaque and mask
// triangles first, then the blend triangles back to front, as GL applications draw transparency.
#include <glint/scene.h>

#include <algorithm>
#include <numeric>

namespace glint {

namespace {

const Material& triangleMaterial(const Object& object, std::size_t t) {
  if (!object.useMeshMaterials || !object.mesh || !object.mesh->hasMaterials()) return object.material;
  const Mesh& mesh = *object.mesh;
  return mesh.materials[mesh.vertexMaterial[mesh.indices[3 * t + 2]]];  // the provoking vertex's
}

// The eye-space z of a world point (negative in front of the camera: smaller is farther).
float eyeDepth(const glm::mat4& eyeFromWorld, const glm::vec3& pWorld) { return (eyeFromWorld * glm::vec4(pWorld, 1.0f)).z; }

}  // namespace

AlphaMode triangleAlphaMode(const Object& object, std::size_t t) { return triangleMaterial(object, t).alphaMode; }

std::vector<std::uint32_t> partIndices(const Mesh& mesh, const DrawPart& part) {
  if (part.allTriangles) return {mesh.indices.begin(), mesh.indices.begin() + std::ptrdiff_t(3 * mesh.triangleCount())};
  std::vector<std::uint32_t> out;
  out.reserve(3 * part.triangles.size());
  for (std::uint32_t t : part.triangles) out.insert(out.end(), &mesh.indices[3 * t], &mesh.indices[3 * t] + 3);
  return out;
}

bool sceneHasAlpha(const Scene& scene) {
  for (const Object& o : scene.objects) {
    if (o.material.alphaMode != AlphaMode::Opaque) return true;
    if (o.useMeshMaterials && o.mesh)
      for (const Material& m : o.mesh->materials)
        if (m.alphaMode != AlphaMode::Opaque) return true;
  }
  return false;
}

std::vector<DrawPart> drawOrder(const Scene& scene, const glm::mat4& eyeFromWorld) {
  std::vector<DrawPart> opaque, blend;
  std::vector<float> blendKey;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    const std::size_t n = o.mesh ? o.mesh->triangleCount() : 0;
    bool anyBlend = false, anyOther = false;
    const bool perTriangle = o.useMeshMaterials && o.mesh && o.mesh->hasMaterials();
    if (perTriangle) {
      for (std::size_t t = 0; t < n; ++t) (triangleAlphaMode(o, t) == AlphaMode::Blend ? anyBlend : anyOther) = true;
    } else {
      (o.material.alphaMode == AlphaMode::Blend ? anyBlend : anyOther) = true;
    }
    if (!anyBlend) {
      opaque.push_back({i, false, true, {}});
      continue;
    }
    DrawPart b{i, true, true, {}};
    if (anyOther) {  // mixed: split by mode
      DrawPart rest{i, false, false, {}};
      b.allTriangles = false;
      for (std::size_t t = 0; t < n; ++t) {
        (triangleAlphaMode(o, t) == AlphaMode::Blend ? b : rest).triangles.push_back(std::uint32_t(t));
      }
      opaque.push_back(std::move(rest));
    }
    if (scene.render.sortTransparent && n > 0) {
      if (b.allTriangles) {
        b.triangles.resize(n);
        std::iota(b.triangles.begin(), b.triangles.end(), 0u);
        b.allTriangles = false;
      }
      const glm::mat4 eyeFromObject = eyeFromWorld * o.worldFromObject;
      const std::vector<std::uint32_t>& idx = o.mesh->indices;
      std::vector<float> depth(n);
      for (std::uint32_t t : b.triangles) {
        const glm::vec3 c = (o.mesh->positions[idx[3 * t]] + o.mesh->positions[idx[3 * t + 1]] + o.mesh->positions[idx[3 * t + 2]]) / 3.0f;
        depth[t] = (eyeFromObject * glm::vec4(c, 1.0f)).z;
      }
      std::stable_sort(b.triangles.begin(), b.triangles.end(), [&](std::uint32_t a, std::uint32_t c) { return depth[a] < depth[c]; });
    }
    const Bounds box = objectBounds(o);
    blendKey.push_back(box.empty() ? 0.0f : eyeDepth(eyeFromWorld, 0.5f * (box.lo + box.hi)));
    blend.push_back(std::move(b));
  }
  std::vector<std::size_t> order(blend.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t c) { return blendKey[a] < blendKey[c]; });
  for (std::size_t k : order) opaque.push_back(std::move(blend[k]));
  return opaque;
}

Scene sceneInDrawOrder(const Scene& scene, const glm::mat4& eyeFromWorld, std::vector<std::uint32_t>* source) {
  const std::vector<DrawPart> parts = drawOrder(scene, eyeFromWorld);
  Scene out = scene;
  out.objects.clear();
  std::vector<std::uint32_t> first(scene.objects.size() + 1, 0);
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    first[i + 1] = first[i] + std::uint32_t(scene.objects[i].mesh ? scene.objects[i].mesh->triangleCount() : 0);
  if (source) source->clear();
  for (const DrawPart& p : parts) {
    const Object& o = scene.objects[p.object];
    out.objects.push_back(o);
    if (p.allTriangles) {
      if (source)
        for (std::uint32_t t = first[p.object]; t < first[p.object + 1]; ++t) source->push_back(t);
      continue;
    }
    auto mesh = std::make_shared<Mesh>(*o.mesh);
    mesh->indices = partIndices(*o.mesh, p);
    if (source)
      for (std::uint32_t t : p.triangles) source->push_back(first[p.object] + t);
    out.objects.back().mesh = std::move(mesh);
  }
  return out;
}

}  // namespace glint
