// The viewer's keys and mouse as changes of the scene, against hand-worked cameras and transforms.
#include "view/view_state.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

namespace glint::view {
namespace {

Scene twoLights() {
  Scene s;
  s.camera.eye = {0.0f, 0.0f, 6.0f};
  s.lights.resize(2);
  s.lights[1].enabled = false;
  Object o;
  o.name = "a";
  o.shading = Shading::Flat;  // a per-object override in the file
  s.objects.push_back(o);
  return s;
}

void expectNear(const glm::vec3& a, const glm::vec3& b, float eps = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, eps);
  EXPECT_NEAR(a.y, b.y, eps);
  EXPECT_NEAR(a.z, b.z, eps);
}

TEST(ViewState, UntouchedLeavesTheSceneExactlyAsLoaded) {
  const Scene file = twoLights();
  const Scene s = applyView(file, ViewState{});
  EXPECT_EQ(s.camera.eye, file.camera.eye);
  EXPECT_TRUE(s.lights[0].enabled);
  EXPECT_FALSE(s.lights[1].enabled);
  EXPECT_EQ(s.objects[0].shading, Shading::Flat);
  EXPECT_EQ(s.objects[0].worldFromObject, glm::mat4(1.0f));
}

TEST(ViewState, NumberKeysToggleTheirLightFromTheFilesValue) {
  const Scene file = twoLights();
  ViewState v;
  toggleLight(v, file, 0);
  toggleLight(v, file, 1);
  Scene s = applyView(file, v);
  EXPECT_FALSE(s.lights[0].enabled);
  EXPECT_TRUE(s.lights[1].enabled);
  toggleLight(v, file, 0);
  EXPECT_TRUE(applyView(file, v).lights[0].enabled);
  toggleLight(v, file, 5);  // no light 6: nothing happens
  toggleLight(v, file, 8);  // beyond the keys
  EXPECT_EQ(applyView(file, v).lights.size(), 2u);
}

TEST(ViewState, FlatAndPerFragmentKeys) {
  Scene file = twoLights();
  file.render.shading = Shading::Gouraud;
  ViewState v;
  toggleFlat(v, file);
  Scene s = applyView(file, v);
  EXPECT_EQ(s.render.shading, Shading::Flat);
  EXPECT_FALSE(s.objects[0].shading.has_value()) << "a key overrides the objects' own shading";
  togglePerFragment(v, file);  // from flat: per-fragment Phong
  EXPECT_EQ(applyView(file, v).render.shading, Shading::Phong);
  toggleFlat(v, file);
  EXPECT_EQ(applyView(file, v).render.shading, Shading::Flat);
  toggleFlat(v, file);
  EXPECT_EQ(applyView(file, v).render.shading, Shading::Phong) << "smooth again keeps per-fragment";
  togglePerFragment(v, file);
  EXPECT_EQ(applyView(file, v).render.shading, Shading::Gouraud);
}

TEST(ViewState, LightModelKeysAndReset) {
  Scene file = twoLights();
  file.lightModel.localViewer = true;
  ViewState v;
  toggleReflection(v, file);
  toggleLocalViewer(v, file);
  toggleTwoSide(v, file);
  Scene s = applyView(file, v);
  EXPECT_EQ(s.render.reflection, Reflection::Phong);
  EXPECT_FALSE(s.lightModel.localViewer);
  EXPECT_TRUE(s.lightModel.twoSide);
  EXPECT_EQ(describe(v, file), "gouraud (objects may differ), phong reflection, infinite viewer, two-sided, lights 1 -2");
  reset(v);
  s = applyView(file, v);
  EXPECT_EQ(s.render.reflection, Reflection::BlinnPhong);
  EXPECT_TRUE(s.lightModel.localViewer);
  EXPECT_FALSE(s.lightModel.twoSide);
}

TEST(ViewState, DragRightTurnsTheCameraLeftAroundTheTarget) {
  const Scene file = twoLights();
  ViewState v;
  orbit(v, ViewState{}, file, 180.0, 0.0);  // 90 degrees
  expectNear(applyView(file, v).camera.eye, {-6.0f, 0.0f, 0.0f});
  orbit(v, ViewState{}, file, -180.0, 0.0);
  expectNear(applyView(file, v).camera.eye, {6.0f, 0.0f, 0.0f});
}

TEST(ViewState, DragDownLooksFromAboveAndStopsShortOfThePole) {
  const Scene file = twoLights();
  ViewState v;
  orbit(v, ViewState{}, file, 0.0, 60.0);  // 30 degrees up
  expectNear(applyView(file, v).camera.eye, {0.0f, 3.0f, 6.0f * std::sqrt(3.0f) / 2.0f});
  orbit(v, ViewState{}, file, 0.0, 1000.0);
  EXPECT_FLOAT_EQ(v.orbitPitch, 89.0f);
  const glm::vec3 eye = applyView(file, v).camera.eye;
  EXPECT_NEAR(eye.y, 6.0f * std::sin(glm::radians(89.0f)), 1e-4f);
  EXPECT_GT(eye.z, 0.0f);
  // A drag continues from the state at the press.
  ViewState start = v;
  orbit(v, start, file, 0.0, -60.0);
  EXPECT_FLOAT_EQ(v.orbitPitch, 59.0f);
}

TEST(ViewState, ZoomScalesTheDistanceOrTheOrthographicWindow) {
  Scene file = twoLights();
  ViewState v;
  zoom(v, 2.0);
  expectNear(applyView(file, v).camera.eye, {0.0f, 0.0f, 6.0f * 0.81f});
  zoom(v, -1000.0);
  EXPECT_FLOAT_EQ(v.zoom, 20.0f);
  file.camera.projection = Projection::Orthographic;
  ViewState w;
  zoom(w, 1.0);
  const Scene s = applyView(file, w);
  EXPECT_EQ(s.camera.eye, file.camera.eye);
  EXPECT_FLOAT_EQ(s.camera.right, 0.9f);
  EXPECT_FLOAT_EQ(s.camera.bottom, -0.9f);
}

TEST(ViewState, SpinTurnsTheObjectsAboutTheTarget) {
  Scene file = twoLights();
  file.camera.center = {1.0f, 0.0f, 0.0f};
  file.camera.eye = {1.0f, 0.0f, 6.0f};
  ViewState v;
  v.spinYaw = 90.0f;  // 18 presses of the right arrow
  const Scene s = applyView(file, v);
  // The point in front of the target, (1, 0, 1), goes to the right of it, (2, 0, 0).
  const glm::vec4 p = s.objects[0].worldFromObject * glm::vec4(1.0f, 0.0f, 1.0f, 1.0f);
  expectNear(glm::vec3(p), {2.0f, 0.0f, 0.0f});
  v.spinYaw = 0.0f;
  v.spinPitch = -90.0f;  // 18 presses of the up arrow: the front goes up
  const glm::vec4 q = applyView(file, v).objects[0].worldFromObject * glm::vec4(1.0f, 0.0f, 1.0f, 1.0f);
  expectNear(glm::vec3(q), {1.0f, 1.0f, 0.0f});
  EXPECT_EQ(applyView(file, v).lights[0].position, file.lights[0].position) << "lights stay";
}

TEST(ViewState, DegenerateCameraIsLeftAlone) {
  Scene file = twoLights();
  file.camera.eye = file.camera.center;
  ViewState v;
  orbit(v, ViewState{}, file, 100.0, 100.0);
  v.spinYaw = 30.0f;
  const Scene s = applyView(file, v);
  EXPECT_EQ(s.camera.eye, file.camera.eye);
  EXPECT_EQ(s.objects[0].worldFromObject, glm::mat4(1.0f));
}

// The teaching lines of one triangle in the z = 0 plane, scaled by 2 along x and moved by
// (1, 0, 0): the vertex normal through the inverse transpose (unit length, then `length`), the
// face normal from the centroid along the counter-clockwise side, the three edges.
TEST(ViewState, TeachingLinesByHand) {
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh->normals = {{0, 0, 1}, {1, 0, 1}, {0, 0, 1}};
  mesh->indices = {0, 1, 2};
  Scene s;
  Object o;
  o.mesh = mesh;
  o.worldFromObject = glm::scale(glm::translate(glm::mat4(1.0f), glm::vec3(1, 0, 0)), glm::vec3(2, 1, 1));
  s.objects.push_back(o);
  const TeachingLines l = teachingLines(s, true, true, true, 0.5f);
  ASSERT_EQ(l.vertexNormals.size(), 6u);
  ASSERT_EQ(l.faceNormals.size(), 2u);
  ASSERT_EQ(l.edges.size(), 6u);
  expectNear(l.vertexNormals[2], {3, 0, 0});
  // (1, 0, 1) through diag(1/2, 1, 1): (0.5, 0, 1) / |.| x 0.5.
  const glm::vec3 n = glm::normalize(glm::vec3(0.5f, 0.0f, 1.0f)) * 0.5f;
  expectNear(l.vertexNormals[3], glm::vec3(3, 0, 0) + n);
  expectNear(l.faceNormals[0], {1.0f + 2.0f / 3.0f, 1.0f / 3.0f, 0.0f});
  expectNear(l.faceNormals[1], {1.0f + 2.0f / 3.0f, 1.0f / 3.0f, 0.5f});
  expectNear(l.edges[0], {1, 0, 0});
  expectNear(l.edges[1], {3, 0, 0});
  expectNear(l.edges[5], {1, 0, 0});
  EXPECT_TRUE(teachingLines(s, false, false, false, 1.0f).edges.empty());
}

TEST(ViewState, TeachingKeysCycle) {
  ViewState v;
  cycleNormals(v);
  EXPECT_TRUE(v.vertexNormals && !v.faceNormals);
  cycleNormals(v);
  EXPECT_TRUE(!v.vertexNormals && v.faceNormals);
  cycleNormals(v);
  EXPECT_TRUE(v.vertexNormals && v.faceNormals);
  cycleNormals(v);
  EXPECT_TRUE(!v.vertexNormals && !v.faceNormals);
  for (TermView t : {TermView::NDotL, TermView::NDotH, TermView::Attenuation, TermView::Spot}) {
    cycleTerm(v);
    EXPECT_EQ(v.term, t);
  }
  cycleTerm(v);
  EXPECT_FALSE(v.term);
}

// Light gizmos: a camera at the origin looking down -z with a 90 degree field of view over a
// 100 x 100 picture, so a point at depth 5 on the picture's right edge is at x = 5.
Scene gizmoScene() {
  Scene s;
  s.image.width = s.image.height = 100;
  s.camera.eye = {0, 0, 0};
  s.camera.center = {0, 0, -1};
  s.camera.up = {0, 1, 0};
  s.camera.fovy = 90.0f;
  Light eyeFrame;
  eyeFrame.position = {0, 0, -5, 1};
  s.lights.push_back(eyeFrame);
  Light world;  // world frame, moved by its transform, w = 2
  world.frame = LightFrame::World;
  world.transform = glm::translate(glm::mat4(1.0f), glm::vec3(1, 0, 0));
  world.position = {0, 2, -8, 2};
  s.lights.push_back(world);
  Light directional;
  directional.position = {0, 0, 2, 0};
  s.lights.push_back(directional);
  return s;
}

TEST(ViewState, PositionalGizmoDragsByHand) {
  const Scene s = gizmoScene();
  const PictureRect r{0, 0, 100, 100};
  expectNear(glm::vec3(*lightMarker(s, 0, r), 0), {50, 50, 0});
  const Light moved = dragLight(s, 0, r, {100, 50});
  expectNear(glm::vec3(moved.position), {5, 0, -5}, 1e-4f);
  EXPECT_FLOAT_EQ(moved.position.w, 1.0f);
  const Light up = dragLight(s, 0, r, {50, 25});  // a quarter of the way down: y = 5 tan(45) / 2
  expectNear(glm::vec3(up.position), {0, 2.5f, -5}, 1e-4f);
}

TEST(ViewState, WorldFrameGizmoKeepsDepthAndW) {
  Scene s = gizmoScene();
  s.camera.eye = {0, 1, 4};  // the world frame is not the eye's
  const PictureRect r{20, 10, 100, 100};
  const glm::vec2 to(70, 40);
  Light moved = dragLight(s, 1, r, to);
  EXPECT_FLOAT_EQ(moved.position.w, 2.0f);
  const glm::mat4 toEye = s.camera.eyeFromWorld() * s.lights[1].transform;
  const glm::vec4 before = toEye * s.lights[1].position, after = toEye * moved.position;
  EXPECT_NEAR(after.z / after.w, before.z / before.w, 1e-4f) << "the eye-space depth is kept";
  s.lights[1] = moved;
  expectNear(glm::vec3(*lightMarker(s, 1, r), 0), glm::vec3(to, 0), 1e-3f);
}

TEST(ViewState, DirectionalGizmoOnTheDiscOfDirections) {
  const Scene s = gizmoScene();
  const PictureRect r{0, 0, 100, 100};
  expectNear(glm::vec3(*lightMarker(s, 2, r), 0), {50, 50, 0});  // towards the eye: the centre
  const Light moved = dragLight(s, 2, r, {50 + 0.6f * 40, 50});   // the disc's radius is 40
  expectNear(glm::vec3(moved.position), glm::vec3(0.6f, 0, 0.8f) * 2.0f, 1e-5f);  // its length kept
  EXPECT_EQ(moved.position.w, 0.0f);
  const Light rim = dragLight(s, 2, r, {50, 0});  // beyond the rim: from straight above
  expectNear(glm::vec3(rim.position), {0, 2, 0}, 1e-5f);
}

}  // namespace
}  // namespace glint::view
