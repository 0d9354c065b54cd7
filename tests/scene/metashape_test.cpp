// Metashape cameras.xml written here from cameras we know, through a chunk
// transform of our choosing (as Metashape writes it: camera → chunk per
// camera, chunk → world once), read back: the same centres, rotations and
// calibration, with Metashape's P1/P2 swapped into OpenCV's p2/p1.

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <glm/matrix.hpp>
#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "guidefield/scene/camera.h"
#include "guidefield/scene/view.h"
#include "test_util.h"

namespace gf {
namespace {

std::string Rows(const glm::dmat3& m) {
  std::ostringstream out;
  out.precision(17);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out << m[c][r] << ' ';
  }
  return out.str();
}

glm::dmat3 RotationAbout(glm::dvec3 axis, double angle) {
  axis = glm::normalize(axis);
  const glm::dmat3 k(0.0, axis.z, -axis.y, -axis.z, 0.0, axis.x, axis.y, -axis.x, 0.0);
  return glm::dmat3(1.0) + std::sin(angle) * k + (1.0 - std::cos(angle)) * (k * k);
}

TEST(Metashape, CamerasThroughAChunkTransformComeBackAsTheyWere) {
  ViewSettings view;
  view.width = 400;
  view.height = 300;
  const std::vector<Camera> truth = {PoseCamera({1.0, 2.0, 30.0}, 1.6, view), PoseCamera({3.0, -1.0, 200.0}, 1.4, view)};
  const glm::dmat3 chunk_rotation = RotationAbout({0.3, -0.5, 0.8}, 1.1);
  const glm::dvec3 chunk_translation(100.0, -20.0, 5.0);
  const double chunk_scale = 0.25;
  std::ostringstream xml;
  xml.precision(17);
  xml << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<document version=\"1.5.0\">\n  <chunk label=\"Chunk 1\">\n"
      << "    <sensors next_id=\"2\">\n"
      << "      <sensor id=\"0\" label=\"cam\" type=\"frame\"><resolution width=\"400\" height=\"300\"/>\n"
      << "        <calibration type=\"frame\" class=\"initial\"><resolution width=\"400\" height=\"300\"/><f>999</f></calibration>\n"
      << "        <calibration type=\"frame\" class=\"adjusted\"><resolution width=\"400\" height=\"300\"/>\n"
      << "          <f>" << truth[0].intrinsics.fx << "</f><cx>3.5</cx><cy>-2.25</cy><k1>0.01</k1><k2>-0.002</k2>"
      << "<k3>0.0003</k3><p1>0.0004</p1><p2>-0.0005</p2></calibration>\n      </sensor>\n"
      << "      <sensor id=\"1\" label=\"pano\" type=\"spherical\"><resolution width=\"2048\" height=\"1024\"/></sensor>\n"
      << "    </sensors>\n    <cameras>\n";
  for (std::size_t k = 0; k < truth.size(); ++k) {
    // camera → chunk: R_k = R_cᵀ Wᵀ, centre R_cᵀ (p − t) / s.
    const glm::dmat3 r = glm::transpose(chunk_rotation) * glm::transpose(truth[k].world_to_camera);
    const glm::dvec3 c = glm::transpose(chunk_rotation) * (truth[k].position - chunk_translation) / chunk_scale;
    xml << "      <camera id=\"" << k << "\" sensor_id=\"0\" label=\"IMG_" << k << ".JPG\"><transform>";
    for (int row = 0; row < 3; ++row) xml << r[0][row] << ' ' << r[1][row] << ' ' << r[2][row] << ' ' << c[row] << ' ';
    xml << "0 0 0 1</transform></camera>\n";
  }
  // A world-aligned panorama: its rotation in the chunk undoes the chunk's. In a
  // <group> folder, as Metashape writes cameras in folders.
  const glm::dmat3 pano_in_chunk = glm::transpose(chunk_rotation);
  xml << "      <camera id=\"7\" sensor_id=\"0\" label=\"not aligned\"/>\n      <group label=\"folder\">\n"
      << "      <camera id=\"8\" sensor_id=\"1\" label=\"pano &amp; co\"><transform>";
  const double pano_centre[3] = {4, 8, 12};
  for (int row = 0; row < 3; ++row) {
    xml << pano_in_chunk[0][row] << ' ' << pano_in_chunk[1][row] << ' ' << pano_in_chunk[2][row] << ' '
        << pano_centre[row] << ' ';
  }
  xml << "0 0 0 1</transform></camera>\n      </group>\n"
      << "    </cameras>\n    <!-- the chunk's georeference -->\n    <transform><rotation>" << Rows(chunk_rotation)
      << "</rotation><translation>" << chunk_translation.x << ' ' << chunk_translation.y << ' ' << chunk_translation.z
      << "</translation><scale>" << chunk_scale << "</scale></transform>\n  </chunk>\n</document>\n";
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(dir, "cameras.xml", xml.str());

  const std::vector<Camera> cameras = LoadMetashapeXml(path);
  ASSERT_EQ(cameras.size(), 3u);  // the unaligned one is left out
  for (std::size_t k = 0; k < truth.size(); ++k) {
    EXPECT_EQ(cameras[k].photo, "IMG_" + std::to_string(k) + ".JPG");
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(cameras[k].position[i], truth[k].position[i], 1e-9);
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(cameras[k].world_to_camera[c][r], truth[k].world_to_camera[c][r], 1e-12);
    }
    const PinholeIntrinsics& i = cameras[k].intrinsics;
    EXPECT_EQ(i.width, 400);
    EXPECT_EQ(i.fx, truth[0].intrinsics.fx);  // the adjusted calibration, not the initial 999
    EXPECT_EQ(i.cx, 200.0 + 3.5);             // cx, cy are offsets from the centre
    EXPECT_EQ(i.cy, 150.0 - 2.25);
    EXPECT_EQ(i.distortion.model, DistortionModel::kOpenCv);
    EXPECT_EQ(i.distortion.k3, 0.0003);
    EXPECT_EQ(i.distortion.p1, -0.0005);  // Metashape's P2
    EXPECT_EQ(i.distortion.p2, 0.0004);   // Metashape's P1
  }
  // The spherical camera: world = s R (4, 8, 12) + t, omnidirectional.
  EXPECT_EQ(cameras[2].model, CameraModel::kOmnidirectional);
  EXPECT_EQ(cameras[2].name, "pano & co");
  const glm::dvec3 pano = chunk_scale * (chunk_rotation * glm::dvec3(4, 8, 12)) + chunk_translation;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(cameras[2].position[i], pano[i], 1e-9);
}

TEST(Metashape, ATurnedPanoramaIsRefused) {
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(
      dir, "turned.xml",
      "<document><chunk><sensors><sensor id=\"1\" type=\"spherical\"/></sensors><cameras>"
      "<camera id=\"0\" sensor_id=\"1\" label=\"pano\"><transform>0 -1 0 0 1 0 0 0 0 0 1 0 0 0 0 1</transform>"
      "</camera></cameras></chunk></document>");
  const std::string message = test::InputErrorMessage(path, [&] { LoadMetashapeXml(path); });
  EXPECT_NE(message.find("spherical camera 'pano' is turned"), std::string::npos) << message;
}

TEST(Metashape, WhatItCannotReadIsNamed) {
  const std::string dir = test::ScratchDir();
  const auto message = [&](const std::string& name, const std::string& text) {
    const std::string path = test::WriteFile(dir, name, text);
    return test::InputErrorMessage(path, [&] { LoadMetashapeXml(path); });
  };
  EXPECT_NE(message("a.xml", "<document><chunk><sensors><sensor id=\"0\" type=\"fisheye\"/></sensors></chunk></document>")
                .find("sensor type 'fisheye' is not supported (supported: frame, spherical)"),
            std::string::npos);
  EXPECT_NE(message("b.xml", "<document>\n<chunk>\n<cameras></chunk></document>").find("b.xml:3: malformed XML"),
            std::string::npos);
  EXPECT_NE(message("c.xml", "<cameras/>").find("not a Metashape cameras.xml"), std::string::npos);
  EXPECT_NE(message("d.xml", "<document><chunk><cameras><camera id=\"0\" sensor_id=\"0\"/></cameras></chunk></document>")
                .find("no aligned camera"),
            std::string::npos);
  EXPECT_NE(message("e.xml",
                    "<document><chunk><sensors><sensor id=\"0\" type=\"frame\"><resolution width=\"4\" height=\"3\"/>"
                    "<calibration><f>10</f><b1>0.5</b1></calibration></sensor></sensors></chunk></document>")
                .find("calibration term b1 is not supported"),
            std::string::npos);
}

}  // namespace
}  // namespace gf
