// Small scenes built in memory for the tests, with geometry simple enough to
// know the answers by hand.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "guidefield/scene/scene.h"

namespace gf::test {

// Adds a quad a, b, c, d (counter-clockwise seen from its front) as two triangles.
void AddQuad(std::vector<glm::vec3>& vertices, std::vector<glm::uvec3>& triangles, glm::vec3 a, glm::vec3 b,
             glm::vec3 c, glm::vec3 d);

// Adds an axis-aligned box with outward-facing sides (all six).
void AddBox(std::vector<glm::vec3>& vertices, std::vector<glm::uvec3>& triangles, glm::vec3 lo, glm::vec3 hi);

// A closed room [0, size]³ whose six walls face inward, split into n × n
// quads per wall, with an outward-facing box pillar inside.
Scene MakeBoxRoom(int n, std::vector<Camera> cameras, const SceneSettings& settings, bool with_pillar = true);

Camera Omni(double x, double y, double z);

SceneSettings SmallViewSettings(int width, int height, double fov_deg);

// Eight pinhole cameras (PoseCamera, width × height, 70°) at eye_height_m
// along the reference bathhouse's walkable area, each looking its own way:
// a reconstruction from ordinary photos of that room.
std::vector<Camera> PinholeBathhouseCameras(double eye_height_m, int width, int height);

}  // namespace gf::test
