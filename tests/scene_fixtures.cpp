#include "scene_fixtures.h"

#include "guidefield/scene/view.h"

#include <string>

namespace gf::test {

void AddQuad(std::vector<glm::vec3>& vertices, std::vector<glm::uvec3>& triangles, glm::vec3 a, glm::vec3 b,
             glm::vec3 c, glm::vec3 d) {
  const unsigned base = static_cast<unsigned>(vertices.size());
  vertices.insert(vertices.end(), {a, b, c, d});
  triangles.push_back({base, base + 1, base + 2});
  triangles.push_back({base, base + 2, base + 3});
}

void AddBox(std::vector<glm::vec3>& v, std::vector<glm::uvec3>& t, glm::vec3 lo, glm::vec3 hi) {
  const glm::vec3 p[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                          {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
  AddQuad(v, t, p[0], p[3], p[2], p[1]);  // bottom, normal −z
  AddQuad(v, t, p[4], p[5], p[6], p[7]);  // top, +z
  AddQuad(v, t, p[0], p[1], p[5], p[4]);  // −y
  AddQuad(v, t, p[1], p[2], p[6], p[5]);  // +x
  AddQuad(v, t, p[2], p[3], p[7], p[6]);  // +y
  AddQuad(v, t, p[3], p[0], p[4], p[7]);  // −x
}

Scene MakeBoxRoom(int n, std::vector<Camera> cameras, const SceneSettings& settings, bool with_pillar) {
  const float s = 4.0f;
  std::vector<glm::vec3> v;
  std::vector<glm::uvec3> t;
  // Each wall as an n × n grid; corner points p(u, w) = origin + u·e1 + w·e2
  // with e1 × e2 pointing into the room.
  auto wall = [&](glm::vec3 origin, glm::vec3 e1, glm::vec3 e2) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const float u0 = float(i) / n, u1 = float(i + 1) / n, w0 = float(j) / n, w1 = float(j + 1) / n;
        AddQuad(v, t, origin + u0 * e1 + w0 * e2, origin + u1 * e1 + w0 * e2, origin + u1 * e1 + w1 * e2,
                origin + u0 * e1 + w1 * e2);
      }
    }
  };
  wall({0, 0, 0}, {s, 0, 0}, {0, s, 0});  // floor, +z
  wall({0, 0, s}, {0, s, 0}, {s, 0, 0});  // ceiling, −z
  wall({0, 0, 0}, {0, 0, s}, {s, 0, 0});  // y = 0, normal +y
  wall({0, s, 0}, {s, 0, 0}, {0, 0, s});  // y = s, −y
  wall({0, 0, 0}, {0, s, 0}, {0, 0, s});  // x = 0, +x
  wall({s, 0, 0}, {0, 0, s}, {0, s, 0});  // x = s, −x
  if (with_pillar) AddBox(v, t, {2.6f, 2.6f, 0.0f}, {3.0f, 3.0f, s});
  SceneSettings settings_with_bounds = settings;
  settings_with_bounds.bounds = {0.2, 0.2, 3.8, 3.8};
  return Scene(Mesh::FromTriangles(std::move(v), std::move(t), "box room"), std::move(cameras),
               settings_with_bounds, "box room");
}

Camera Omni(double x, double y, double z) {
  Camera camera;
  camera.name = "omni";
  camera.position = {x, y, z};
  return camera;
}

SceneSettings SmallViewSettings(int width, int height, double fov_deg) {
  SceneSettings settings;
  settings.view.width = width;
  settings.view.height = height;
  settings.view.fov_deg = fov_deg;
  settings.bounds = {-100, -100, 100, 100};
  return settings;
}

std::vector<Camera> PinholeBathhouseCameras(double eye_height_m, int width, int height) {
  ViewSettings view;
  view.width = width;
  view.height = height;
  std::vector<Camera> cameras;
  for (const Pose& pose : {Pose{1.5, 1.2, 0}, Pose{3.0, 1.0, 45}, Pose{4.5, 1.5, 90}, Pose{4.6, 3.0, 160},
                           Pose{4.0, 4.6, 200}, Pose{2.5, 4.6, 250}, Pose{1.2, 3.5, 300}, Pose{2.0, 2.5, 20}}) {
    cameras.push_back(PoseCamera(pose, eye_height_m, view));
  }
  return cameras;
}

}  // namespace gf::test
