// Per-vertex lighting: glint's equation (glint::shade) against the lit colours Mesa returns in
// GL_FEEDBACK mode (GL_3D_COLOR), vertex by vertex, within 1/255 per channel.
//
// The inputs are the ones glint's rasterizer uses: pEye = eyeFromObject * p and
// nEye = normalize(normalMatrix(eyeFromObject) * n); for a back-facing triangle under two-sided
// lighting the back material and -nEye. Feedback returns vertices after clipping, so only scenes
// with nothing clipped are compared. With separate specular, feedback carries only the primary
// colour (Mesa st_feedback.c reads VARYING_SLOT_COL0), so the primary colour is compared then.
#include "mesa_gl.h"
#include "mesa_test_util.h"

#include <glint/io.h>
#include <glint/lighting.h>
#include <glint/shapes.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace glint::mesa::test {
namespace {

// The eye-space normal as render.normalize defines it (§2.11.3): renormalized (GL_NORMALIZE),
// rescaled by GL_RESCALE_NORMAL's factor, or as the normal matrix leaves it.
glm::vec3 eyeNormal(NormalizeMode mode, const glm::mat3& normalFromObject, const glm::vec3& n) {
  const glm::vec3 e = normalFromObject * n;
  if (mode == NormalizeMode::Always) return glm::normalize(e);
  if (mode == NormalizeMode::Rescale) return e / glm::length(normalFromObject[2]);
  return e;
}

constexpr float kColorTolerance = 1.0f / 255.0f;
constexpr float kPositionTolerance = 0.01f;  // window pixels
// Triangles this close to edge-on may be culled or face either way by rounding alone.
constexpr float kDegenerateArea = 1e-3f;  // doubled area in pixels^2

struct VertexResult {
  std::size_t vertices = 0, triangles = 0;
  float maxColorDiff = 0.0f, maxPositionDiff = 0.0f;
  std::size_t colorFailures = 0;
};

// Compares Mesa's feedback for `scene` against glint's lighting; adds gtest failures.
VertexResult compareFeedback(const Scene& scene, const std::string& label) {
  VertexResult r;
  const std::vector<FeedbackPolygon> polys = feedbackPolygons(scene);
  const int w = scene.image.width, h = scene.image.height;
  const glm::mat4 eyeFromWorld = scene.camera.eyeFromWorld();
  const glm::mat4 clipFromEye = scene.camera.clipFromEye(w, h);
  const LightingState lighting = makeLightingState(scene, eyeFromWorld);
  const bool separate = scene.lightModel.colorControl == ColorControl::SeparateSpecular;

  std::size_t next = 0;  // next feedback polygon
  for (std::size_t oi = 0; oi < scene.objects.size(); ++oi) {
    const Object& o = scene.objects[oi];
    if (!o.mesh) continue;
    const Mesh& mesh = *o.mesh;
    const glm::mat4 eyeFromObject = eyeFromWorld * o.worldFromObject;
    const glm::mat3 normalFromObject = normalMatrix(eyeFromObject);
    const PreparedMaterial front = prepareMaterial(lighting, o.material);
    const PreparedMaterial back = prepareMaterial(lighting, o.back());
    // Mesh materials (OBJ usemtl, glTF primitives): each vertex's own, on both faces.
    std::vector<PreparedMaterial> meshMaterials;
    const bool perVertex = o.useMeshMaterials && mesh.hasMaterials();
    if (perVertex)
      for (const Material& m : mesh.materials) meshMaterials.push_back(prepareMaterial(lighting, m));
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
      glm::vec3 win[3], pEye[3], nEye[3];
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t i = mesh.indices[3 * t + std::size_t(k)];
        const glm::vec4 pe = eyeFromObject * glm::vec4(mesh.positions[i], 1.0f);
        const glm::vec4 clip = clipFromEye * pe;
        const glm::vec3 ndc = glm::vec3(clip) / clip.w;
        // Viewport (0, 0, w, h) and depth range (0, 1), OpenGL 2.1 §2.11.1; y up.
        win[k] = {(ndc.x + 1.0f) * 0.5f * float(w), (ndc.y + 1.0f) * 0.5f * float(h), (ndc.z + 1.0f) * 0.5f};
        pEye[k] = glm::vec3(pe);
        nEye[k] = eyeNormal(scene.render.normalize, normalFromObject, mesh.normals[i]);
      }
      // §2.14.1 / §3.5.1: facing from the signed area in window coordinates, counter-clockwise front.
      const float area = (win[1].x - win[0].x) * (win[2].y - win[0].y) - (win[2].x - win[0].x) * (win[1].y - win[0].y);
      const bool frontFacing = area > 0.0f;
      const bool culled = (scene.render.cull == Cull::Back && !frontFacing) ||
                          (scene.render.cull == Cull::Front && frontFacing) || area == 0.0f;
      const bool degenerate = std::abs(area) < kDegenerateArea;

      // Does the next feedback polygon belong to this triangle?
      std::vector<int> match;  // feedback vertex -> triangle vertex
      if (next < polys.size() && polys[next].object == oi && polys[next].vertices.size() == 3) {
        for (const FeedbackVertex& v : polys[next].vertices) {
          int best = -1;
          float bestD = kPositionTolerance;
          for (int k = 0; k < 3; ++k) {
            const float d = std::max(std::abs(v.window.x - win[k].x), std::abs(v.window.y - win[k].y));
            if (d <= bestD) {
              bestD = d;
              best = k;
            }
          }
          match.push_back(best);
        }
        if (std::find(match.begin(), match.end(), -1) != match.end()) match.clear();
      }
      if (match.empty()) {
        if (!culled && !degenerate)
          ADD_FAILURE() << label << ": object " << oi << " triangle " << t << " (area " << area
                        << " px^2) is missing from Mesa's feedback (was anything clipped?)";
        continue;
      }
      if (culled && !degenerate)
        ADD_FAILURE() << label << ": object " << oi << " triangle " << t << " should have been culled";
      ++next;
      ++r.triangles;
      const bool useBack = scene.lightModel.twoSide && !frontFacing;
      if (degenerate) continue;  // its facing is a matter of rounding
      const FeedbackPolygon& p = polys[next - 1];
      for (std::size_t fv = 0; fv < 3; ++fv) {
        const int k = match[fv];
        const std::uint32_t vi = mesh.indices[3 * t + std::size_t(k)];
        const PreparedMaterial& f = perVertex ? meshMaterials[mesh.vertexMaterial[vi]] : front;
        const PreparedMaterial& b = perVertex ? meshMaterials[mesh.vertexMaterial[vi]] : back;
        const LitColor lit = useBack ? shade(lighting, b, pEye[k], -nEye[k]) : shade(lighting, f, pEye[k], nEye[k]);
        const glm::vec4 expected = separate ? lit.primary : combine(lit);
        const glm::vec4 got = p.vertices[fv].color;
        const glm::vec4 diff = glm::abs(expected - got);
        const float d = std::max(std::max(diff.r, diff.g), std::max(diff.b, diff.a));
        r.maxColorDiff = std::max(r.maxColorDiff, d);
        const glm::vec3 dp = glm::abs(p.vertices[fv].window - win[k]);
        r.maxPositionDiff = std::max(r.maxPositionDiff, std::max(dp.x, dp.y));
        ++r.vertices;
        if (d > kColorTolerance) {
          if (++r.colorFailures <= 5)
            ADD_FAILURE() << label << ": object " << oi << " triangle " << t << " vertex " << k
                          << (useBack ? " (back)" : " (front)") << ": glint " << expected.r << "," << expected.g
                          << "," << expected.b << "," << expected.a << " mesa " << got.r << "," << got.g << ","
                          << got.b << "," << got.a << " (diff " << d * 255.0f << "/255)";
        }
      }
    }
  }
  if (next != polys.size()) ADD_FAILURE() << label << ": " << polys.size() - next << " unexpected feedback polygons";
  if (r.colorFailures > 5) ADD_FAILURE() << label << ": " << r.colorFailures << " vertices in all off by more than 1/255";
  std::printf("[ feedback ] %s: %zu triangles, %zu vertices, max colour diff %.3f/255, max position diff %.4f px\n",
              label.c_str(), r.triangles, r.vertices, r.maxColorDiff * 255.0f, r.maxPositionDiff);
  return r;
}

// ---------------------------------------------------------------------------------------------
// The scene files whose geometry lies wholly inside the view volume.

TEST(MesaFeedback, SceneFiles) {
  int compared = 0;
  for (const auto& file : sceneFiles()) {
    const Scene scene = loadScene(file);
    if (!nothingClipped(scene)) continue;
    SCOPED_TRACE(file.filename().string());
    VertexResult r = compareFeedback(scene, file.filename().string());
    EXPECT_GT(r.vertices, 0u);
    ++compared;
  }
  EXPECT_GE(compared, 5) << "too few unclipped scenes in " << sceneDir().string();
}

// ---------------------------------------------------------------------------------------------
// Hand-made configurations, one lighting feature each in isolation.

Scene sphereScene(int subdivisions = 3) {
  Scene s;
  s.image.width = s.image.height = 128;
  Object o;
  o.name = "sphere";
  o.mesh = std::make_shared<const Mesh>(makeSphere(1.2f, subdivisions, SphereBase::Tetrahedron, SphereNormals::Vertex));
  o.material.ambient = {0.25f, 0.2f, 0.15f, 1.0f};
  o.material.diffuse = {0.7f, 0.5f, 0.3f, 0.8f};
  o.material.specular = {0.6f, 0.6f, 0.6f, 1.0f};
  o.material.shininess = 25.0f;
  s.objects.push_back(o);
  return s;
}

TEST(MesaFeedback, SpotWithAllAttenuationTerms) {
  Scene s = sphereScene();
  Light l;
  l.position = {0.5f, 0.8f, 2.5f, 1.0f};
  l.spotDirection = {-0.2f, -0.3f, -1.0f};
  l.spotCutoff = 35.0f;
  l.spotExponent = 6.0f;
  l.attenuation = {0.5f, 0.3f, 0.2f};
  l.ambient = {0.2f, 0.1f, 0.1f, 1.0f};
  s.lights.push_back(l);
  compareFeedback(s, "spot with constant, linear and quadratic attenuation");
  s.lightModel.localViewer = true;
  compareFeedback(s, "same, local viewer");
}

TEST(MesaFeedback, DirectionalSpotAndInfiniteViewer) {
  Scene s = sphereScene();
  Light l;
  l.position = {1.0f, 1.0f, 2.0f, 0.0f};
  l.spotDirection = {-0.5f, -0.5f, -1.0f};
  l.spotCutoff = 30.0f;  // the spot term of a directional light is constant over the scene
  l.spotExponent = 10.0f;
  s.lights.push_back(l);
  Light dim = l;
  dim.spotCutoff = 5.0f;  // outside its cone: contributes nothing, not even ambient
  dim.ambient = {1.0f, 0.0f, 0.0f, 1.0f};
  s.lights.push_back(dim);
  compareFeedback(s, "directional spot lights");
}

TEST(MesaFeedback, EightMixedLights) {
  Scene s = sphereScene(4);
  s.lightModel.ambient = {0.05f, 0.1f, 0.05f, 1.0f};
  s.lightModel.localViewer = true;
  for (int i = 0; i < 8; ++i) {
    Light l;
    const float a = float(i) * 0.785f;
    l.frame = i % 2 ? LightFrame::World : LightFrame::Eye;
    l.position = {3.0f * std::cos(a), 2.0f * std::sin(a), 2.0f + float(i % 3), i % 4 == 3 ? 0.0f : 1.0f};
    l.diffuse = {0.15f + 0.05f * float(i % 3), 0.1f + 0.04f * float(i % 4), 0.2f, 1.0f};
    l.specular = {0.2f, 0.15f + 0.05f * float(i % 2), 0.25f, 1.0f};
    l.ambient = {0.02f * float(i), 0.01f, 0.0f, 1.0f};
    if (i % 3 == 1) l.attenuation = {1.0f, 0.1f * float(i), 0.02f};
    if (i == 2 || i == 5) {
      l.spotDirection = -glm::vec3(l.position) + glm::vec3(0.3f, 0.0f, 0.0f);
      l.spotCutoff = 25.0f + 5.0f * float(i);
      l.spotExponent = float(i);
    }
    if (i == 6) l.transform = glm::mat4(0.0f, 1.0f, 0.0f, 0.0f, -1.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f,
                                        0.5f, 0.0f, 0.0f, 1.0f);  // rotate 90 about z, then translate
    s.lights.push_back(l);
  }
  s.camera.eye = {1.0f, 2.0f, 5.0f};
  compareFeedback(s, "eight mixed lights");
}

TEST(MesaFeedback, MeshMaterialsPerVertex) {
  // The sphere unshared, its triangles in three materials by turns (as the OBJ and glTF loaders
  // give them), lit two-sided (back faces too, with the negated normal): every vertex with its own material.
  Scene s = sphereScene(2);
  s.lightModel.twoSide = true;
  s.lights.resize(2);
  s.lights[0].position = {1.0f, 2.0f, 3.0f, 0.0f};
  s.lights[1].position = {-0.5f, 0.3f, 0.2f, 1.0f};  // positional, near the eye
  s.lights[1].diffuse = {0.3f, 0.6f, 0.9f, 1.0f};
  const Mesh& shared = *s.objects[0].mesh;
  Mesh m;
  for (std::size_t t = 0; t < shared.triangleCount(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = shared.indices[3 * t + std::size_t(k)];
      m.indices.push_back(std::uint32_t(m.positions.size()));
      m.positions.push_back(shared.positions[i]);
      m.normals.push_back(shared.normals[i]);
      m.vertexMaterial.push_back(std::uint16_t(t % 3));
    }
  m.materials.resize(3);
  m.materials[0].diffuse = {0.9f, 0.2f, 0.1f, 1.0f};
  m.materials[1].diffuse = {0.1f, 0.8f, 0.2f, 0.6f};
  m.materials[1].specular = {0.8f, 0.8f, 0.8f, 1.0f};
  m.materials[1].shininess = 40.0f;
  m.materials[2].emission = {0.1f, 0.0f, 0.2f, 1.0f};
  m.materials[2].ambient = {0.5f, 0.5f, 0.1f, 1.0f};
  m.materialNames = {"red", "green", "glow"};
  s.objects[0].mesh = std::make_shared<const Mesh>(std::move(m));
  s.objects[0].useMeshMaterials = true;
  const VertexResult r = compareFeedback(s, "mesh materials, two-sided");
  EXPECT_GT(r.vertices, 0u);
}

TEST(MesaFeedback, TwoSidedBackMaterial) {
  Scene s = sphereScene();
  s.lightModel.twoSide = true;
  Material back;
  back.ambient = {0.1f, 0.1f, 0.4f, 1.0f};
  back.diffuse = {0.2f, 0.3f, 0.9f, 0.6f};
  back.specular = {1.0f, 1.0f, 0.5f, 1.0f};
  back.emission = {0.05f, 0.0f, 0.05f, 1.0f};
  back.shininess = 8.0f;
  s.objects[0].backMaterial = back;
  Light l;
  l.position = {0.2f, 0.3f, -4.0f, 1.0f};  // behind the sphere: the far, back-facing half is lit
  s.lights.push_back(l);
  Light head;
  head.diffuse = head.specular = {0.3f, 0.3f, 0.3f, 1.0f};
  s.lights.push_back(head);
  compareFeedback(s, "two-sided, no culling (both facings)");
  s.lightModel.twoSide = false;
  compareFeedback(s, "one-sided: back faces with the front material and unflipped normal");
  s.lightModel.twoSide = true;
  s.render.cull = Cull::Front;
  compareFeedback(s, "two-sided, front faces culled");
}

TEST(MesaFeedback, SeparateSpecularPrimary) {
  Scene s = sphereScene();
  s.lightModel.colorControl = ColorControl::SeparateSpecular;
  s.lightModel.ambient = {0.8f, 0.8f, 0.8f, 1.0f};
  s.objects[0].material.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  Light l;
  l.position = {1.0f, 1.0f, 3.0f, 1.0f};
  s.lights.push_back(l);
  compareFeedback(s, "separate specular (primary colour)");
}

TEST(MesaFeedback, NonUniformScaleAndShininessExtremes) {
  Scene s = sphereScene(4);
  s.objects[0].worldFromObject = glm::mat4(1.5f, 0.3f, 0.0f, 0.0f,  // sheared, non-uniform
                                           0.0f, 0.5f, 0.0f, 0.0f,  //
                                           0.2f, 0.0f, 0.8f, 0.0f,  //
                                           0.1f, -0.2f, 0.0f, 1.0f);
  s.objects[0].material.shininess = 128.0f;
  s.objects[0].material.emission = {0.1f, 0.0f, 0.05f, 1.0f};
  Light l;
  l.frame = LightFrame::World;
  l.position = {-2.0f, 2.0f, 3.0f, 1.0f};
  s.lights.push_back(l);
  compareFeedback(s, "non-uniform scale, shininess 128");
  s.objects[0].material.shininess = 0.0f;
  s.objects[0].material.specular = {0.3f, 0.2f, 0.1f, 1.0f};
  compareFeedback(s, "non-uniform scale, shininess 0");
  s.camera.projection = Projection::Orthographic;
  s.camera.left = s.camera.bottom = -2.0f;
  s.camera.right = s.camera.top = 2.0f;
  s.lightModel.localViewer = true;
  compareFeedback(s, "orthographic, local viewer");
}

TEST(MesaFeedback, FlatShadingStillReportsEachVertex) {
  // Feedback returns every vertex's own lit colour, flat or smooth (the flattening to the
  // provoking vertex happens at rasterization), so the lighting comparison holds for both.
  Scene s = sphereScene();
  s.render.shading = Shading::Flat;
  Light l;
  l.position = {1.0f, 2.0f, 3.0f, 1.0f};
  s.lights.push_back(l);
  compareFeedback(s, "flat shading");
}

// A known Mesa deviation, pinned so that the workaround in the scene set stays justified.
// OpenGL 2.1 §2.14.1: with shininess 0, (n⊙h)^0 = 1, so the whole specular colour appears where
// n·L > 0 (glint does this). Mesa 22 ffvertex_prog.c build_lighting(): when the material's
// shininess is 0 (material_shininess_is_zero) it computes `DP3 dots, normal, VPpli` into all four
// components, skipping the half vector and the exponent; for a light with distance attenuation or
// a spot cone it then runs `LIT lit, dots`, so the specular factor becomes (n·L)^(n·L) instead of 1.
// (Unattenuated lights take emit_degenerate_lit() and are right.) The differential scenes
// therefore light shininess-0 materials only with unattenuated, non-spot lights.
TEST(MesaFeedback, KnownMesaDeviationShininessZeroUnderAttenuatedLight) {
  Scene s = sphereScene();
  s.lightModel.ambient = {0.0f, 0.0f, 0.0f, 1.0f};
  Material& m = s.objects[0].material;
  m.ambient = m.diffuse = {0.0f, 0.0f, 0.0f, 1.0f};
  m.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  m.shininess = 0.0f;
  Light l;
  l.position = {1.0f, 1.0f, 3.0f, 1.0f};
  l.attenuation = {1.0f, 0.05f, 0.0f};
  s.lights.push_back(l);
  const Mesh& mesh = *s.objects[0].mesh;
  const glm::mat4 eyeFromObject = s.camera.eyeFromWorld();
  const LightingState lighting = makeLightingState(s, s.camera.eyeFromWorld());
  const std::vector<FeedbackPolygon> polys = feedbackPolygons(s);
  ASSERT_EQ(polys.size(), mesh.triangleCount());
  int litVertices = 0;
  float maxMesaDiff = 0.0f, maxGlintSpecDeficit = 0.0f;
  for (std::size_t t = 0; t < polys.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      // Without clipping or culling Mesa keeps each triangle's vertex order.
      const std::uint32_t i = mesh.indices[3 * t + std::size_t(k)];
      const glm::vec3 pEye = glm::vec3(eyeFromObject * glm::vec4(mesh.positions[i], 1.0f));
      const glm::vec3 nEye = glm::normalize(normalMatrix(eyeFromObject) * mesh.normals[i]);
      const glm::vec3 d = glm::vec3(l.position) - pEye;
      const float dist = glm::length(d);
      const float nDotL = glm::dot(nEye, d / dist);
      if (nDotL <= 0.0f) continue;
      ++litVertices;
      const float att = 1.0f / (l.attenuation.x + l.attenuation.y * dist);
      const float mesaModel = std::min(1.0f, att * std::pow(nDotL, nDotL));
      maxMesaDiff = std::max(maxMesaDiff, std::abs(polys[t].vertices[std::size_t(k)].color.r - mesaModel));
      const float glint = combine(shade(lighting, m, pEye, nEye)).r;
      maxGlintSpecDeficit = std::max(maxGlintSpecDeficit, std::abs(glint - std::min(1.0f, att)));
    }
  EXPECT_GT(litVertices, 100);
  EXPECT_LE(maxMesaDiff, kColorTolerance) << "Mesa no longer computes (n.L)^(n.L): revisit this test and the scenes";
  EXPECT_LE(maxGlintSpecDeficit, kColorTolerance) << "glint must give att * specular for shininess 0";
  std::printf("[ feedback ] shininess 0 under an attenuated light: Mesa matches (n.L)^(n.L) within %.3f/255\n",
              maxMesaDiff * 255.0f);
}

}  // namespace
}  // namespace glint::mesa::test
