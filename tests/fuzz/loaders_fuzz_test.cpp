// Fuzzing every file loader of the library (fuzz/fuzz_driver.h): mutated
// seeds from tests/fuzz/corpus/ must load into something consistent or be
// refused with a one-line gf::Error; never crash, hang or throw anything
// else. Fuzz.* mutates (GF_FUZZ_CASES cases per seed for a long run),
// FuzzCorpus.* checks that the seeds themselves load, FuzzRegression.*
// replays the findings kept in tests/fuzz/regressions/.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <gtest/gtest.h>

#include "fuzz/fuzz_driver.h"
#include "guidefield/core/units.h"
#include "guidefield/scene/camera.h"
#include "guidefield/scene/mesh.h"
#include "guidefield/scene/scene.h"
#include "guidefield/scenes/truth.h"
#include "guidefield/sources/cache.h"
#include "guidefield/sources/direct_field.h"
#include "guidefield/sources/global_surrogate.h"
#include "guidefield/sources/grid.h"
#include "guidefield/study/reference.h"
#include "guidefield/study/truth_study.h"
#include "internal/hash.h"

namespace gf {
namespace {

// Seeds per loader are 2 or 3; this many mutations each is a few thousand
// cases per loader, the whole suite well under a minute in Release.
constexpr std::size_t kCases = 2000;

// The fingerprint and grid options the container seeds were written with.
constexpr std::uint64_t kFingerprint = 0x5eedf00d5eedf00dull;
GridOptions SeedGridOptions() {
  GridOptions options;
  options.columns = 3;
  options.rows = 2;
  options.headings = 4;
  options.spacing_m = 0.5;
  return options;
}

bool Finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool Finite(const PoseGradient& g) { return std::isfinite(g.d_dx) && std::isfinite(g.d_dy) && std::isfinite(g.d_dtheta); }
bool Finite(const Pose& p) { return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.theta_deg); }

// What Mesh promises of every mesh it builds (mesh.h): faces left, finite
// vertices within the coordinate limit, indices in range, per-face data of
// the right size with areas of at least 1e-12 m² and unit normals, bounds
// that hold every vertex.
std::string MeshProblem(const Mesh& mesh) {
  std::ostringstream out;
  if (mesh.FaceCount() == 0) return "a mesh without faces";
  const auto& v = mesh.Vertices();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const glm::dvec3 p(v[i]);
    if (!Finite(p)) return "vertex " + std::to_string(i) + " is not finite";
    if (!PointWithinCoordinateLimit(p)) return "vertex " + std::to_string(i) + " beyond the coordinate limit";
    for (int k = 0; k < 3; ++k) {
      if (p[k] < mesh.BoundsMin()[k] || p[k] > mesh.BoundsMax()[k]) return "vertex outside the bounds";
    }
  }
  if (mesh.FaceCentres().size() != mesh.FaceCount() || mesh.FaceNormals().size() != mesh.FaceCount() ||
      mesh.FaceAreas().size() != mesh.FaceCount()) {
    return "per-face data of another size than the faces";
  }
  for (std::size_t f = 0; f < mesh.FaceCount(); ++f) {
    const glm::uvec3 t = mesh.Triangles()[f];
    if (t.x >= v.size() || t.y >= v.size() || t.z >= v.size()) {
      out << "face " << f << " has an index out of range (" << t.x << " " << t.y << " " << t.z << " of "
          << v.size() << ")";
      return out.str();
    }
    if (!(mesh.FaceAreas()[f] >= 1e-12) || !std::isfinite(mesh.FaceAreas()[f])) return "a face of area below 1e-12";
    const glm::dvec3 n = mesh.FaceNormals()[f];
    if (!Finite(n) || std::abs(glm::length(n) - 1.0) > 1e-6) return "a face normal that is not a unit vector";
    if (!Finite(mesh.FaceCentres()[f])) return "a face centre that is not finite";
  }
  return "";
}

// What the camera readers promise (camera.h): cameras, each with a finite
// centre; a pinhole with a rotation (orthonormal, determinant +1), positive
// focal lengths and image size, a finite principal point and distortion.
std::string CamerasProblem(const std::vector<Camera>& cameras) {
  if (cameras.empty()) return "no cameras";
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    const Camera& c = cameras[k];
    const std::string which = "camera " + std::to_string(k) + " ";
    if (!Finite(c.position)) return which + "has a non-finite centre";
    if (c.model != CameraModel::kPinhole) continue;
    const glm::dmat3 r = c.world_to_camera;
    const glm::dmat3 e = r * glm::transpose(r) - glm::dmat3(1.0);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        if (!(std::abs(e[i][j]) <= 1e-6)) return which + "has a rotation that is not orthonormal";
      }
    }
    if (!(glm::determinant(r) > 0.0)) return which + "has a rotation of determinant -1";
    const PinholeIntrinsics& in = c.intrinsics;
    if (!(in.fx > 0.0 && in.fy > 0.0 && std::isfinite(in.fx) && std::isfinite(in.fy))) {
      return which + "has a focal length that is not finite and positive";
    }
    if (!std::isfinite(in.cx) || !std::isfinite(in.cy)) return which + "has a non-finite principal point";
    if (in.width <= 0 || in.height <= 0) return which + "has an image size that is not positive";
    const LensDistortion& d = in.distortion;
    for (double x : {d.k1, d.k2, d.k3, d.p1, d.p2}) {
      if (!std::isfinite(x)) return which + "has a non-finite distortion coefficient";
    }
  }
  return "";
}

// Recomputes the trailing FNV-1a of a guidefield container file
// (internal/binary_io.h) so that the mutation reaches the payload's parser.
void FixChecksum(std::string& bytes) {
  constexpr std::size_t kChecksum = sizeof(std::uint64_t);
  if (bytes.size() < 8 + 4 + 8 + kChecksum) return;  // shorter than a header: a truncation to test as such
  const std::size_t end = bytes.size() - kChecksum;
  const std::uint64_t hash = Fnv1a64(bytes.data(), end);
  std::memcpy(&bytes[end], &hash, kChecksum);
}

// ---------------------------------------------------------------------------
// Meshes

fuzz::Target MeshTarget(const std::string& name) {
  return {name, [](const std::string& path) { return MeshProblem(Mesh::Load(path)); }, "", {}};
}
fuzz::Target MeshPly() { return MeshTarget("mesh_ply"); }
fuzz::Target MeshObj() { return MeshTarget("mesh_obj"); }
fuzz::Target MeshOff() { return MeshTarget("mesh_off"); }
fuzz::Target MeshStl() { return MeshTarget("mesh_stl"); }

GF_FUZZ_TESTS(MeshPly, MeshPly, kCases)
GF_FUZZ_TESTS(MeshObj, MeshObj, kCases)
GF_FUZZ_TESTS(MeshOff, MeshOff, kCases)
GF_FUZZ_TESTS(MeshStl, MeshStl, kCases)

// ---------------------------------------------------------------------------
// Cameras

fuzz::Target CamerasJson() {
  return {"cameras_json", [](const std::string& path) { return CamerasProblem(LoadCamerasJson(path)); }, "", {}};
}
// A folder with cameras.txt and images.txt; either file is mutated.
fuzz::Target ColmapText() {
  return {"colmap_text", [](const std::string& dir) { return CamerasProblem(LoadColmapText(dir)); }, "", {}};
}
fuzz::Target ColmapBinary() {
  return {"colmap_binary", [](const std::string& dir) { return CamerasProblem(LoadColmapBinary(dir)); }, "", {}};
}
fuzz::Target MetashapeXml() {
  return {"metashape_xml", [](const std::string& path) { return CamerasProblem(LoadMetashapeXml(path)); }, "", {}};
}

GF_FUZZ_TESTS(CamerasJson, CamerasJson, kCases)
GF_FUZZ_TESTS(ColmapText, ColmapText, kCases)
GF_FUZZ_TESTS(ColmapBinary, ColmapBinary, kCases)
GF_FUZZ_TESTS(MetashapeXml, MetashapeXml, kCases)

// ---------------------------------------------------------------------------
// Scene, truth, reference and trajectory files

// scene.json mutated beside a valid mesh and cameras (fuzzed on their own above).
fuzz::Target SceneJson() {
  return {"scene_json",
          [](const std::string& dir) {
            const Scene scene = Scene::Load(dir + "/scene.json");
            std::string problem = MeshProblem(scene.GetMesh());
            if (problem.empty()) problem = CamerasProblem(scene.Cameras());
            if (!problem.empty()) return problem;
            for (const Camera& c : scene.Cameras()) {
              if (!PointWithinCoordinateLimit(c.position)) return std::string("a camera beyond the coordinate limit");
            }
            const SceneSettings& s = scene.Settings();
            if (!WithinCoordinateLimit(s.eye_height_m)) return std::string("eye height beyond the coordinate limit");
            const Bounds& b = s.bounds;
            if (!(WithinCoordinateLimit(b.xmin) && WithinCoordinateLimit(b.xmax) && WithinCoordinateLimit(b.ymin) &&
                  WithinCoordinateLimit(b.ymax))) {
              return std::string("bounds beyond the coordinate limit");
            }
            if (!(b.xmin <= b.xmax && b.ymin <= b.ymax)) return std::string("empty bounds");
            if (s.view.width <= 0 || s.view.height <= 0) return std::string("a view size that is not positive");
            if (!(s.view.fov_deg > 0.0 && s.view.fov_deg < 180.0)) return std::string("a field of view outside (0, 180)");
            if (!std::isfinite(s.c_invisible)) return std::string("a non-finite c_invisible");
            return std::string();
          },
          "scene.json", {}};
}

fuzz::Target TruthJson() {
  return {"truth_json",
          [](const std::string& dir) {
            const TruthScene truth = LoadTruth(dir + "/truth.json");
            if (!truth.albedo) return std::string("no albedo function");
            if (truth.texture != "bathhouse") return "an unknown texture '" + truth.texture + "' accepted";
            return MeshProblem(truth.mesh);
          },
          "truth.json", {}};
}

fuzz::Target ReferenceJson() {
  return {"reference_json",
          [](const std::string& path) {
            const ReferenceSet set = LoadReferenceJson(path);
            for (const ReferencePose& r : set.poses) {
              if (!Finite(r.pose) || !WithinCoordinateLimit(r.pose.x_m) || !WithinCoordinateLimit(r.pose.y_m)) {
                return std::string("a pose that is not finite or beyond the coordinate limit");
              }
              if (!std::isfinite(r.phi) || !Finite(r.gradient) || !Finite(r.gradient_forward) ||
                  !Finite(r.gradient_backward) || !Finite(r.uncertainty)) {
                return std::string("a non-finite phi or gradient");
              }
            }
            return std::string();
          },
          "", {}};
}

fuzz::Target TrajectoryCsv() {
  return {"trajectory_csv",
          [](const std::string& path) {
            const TimedPoses read = ReadTrajectoryPoses(path);
            if (read.poses.empty()) return std::string("no rows accepted");
            if (read.poses.size() != read.times_s.size()) return std::string("poses and times of different counts");
            for (std::size_t i = 0; i < read.poses.size(); ++i) {
              if (!Finite(read.poses[i]) || !std::isfinite(read.times_s[i])) return std::string("a non-finite row");
            }
            return std::string();
          },
          "", {}};
}

GF_FUZZ_TESTS(SceneJson, SceneJson, kCases)
GF_FUZZ_TESTS(TruthJson, TruthJson, kCases)
GF_FUZZ_TESTS(ReferenceJson, ReferenceJson, 2 * kCases)
GF_FUZZ_TESTS(TrajectoryCsv, TrajectoryCsv, kCases)

// ---------------------------------------------------------------------------
// The field's binary files (internal/binary_io.h's container): mutated, and
// mostly with the checksum made right again.

const FormulaField& SeedField() {
  static const FormulaField field(
      "fuzz", [](const Pose& p) { return 0.1 + 0.2 * p.x_m - 0.05 * p.y_m + 0.01 * std::cos(p.theta_deg * M_PI / 180); },
      [](const Pose& p) { return PoseGradient{0.2, -0.05, -0.01 * std::sin(p.theta_deg * M_PI / 180) * M_PI / 180}; });
  return field;
}

// values.gfcache is a value cache, gradients.gfcache one with gradients
// (each refuses the other's magic).
fuzz::Target CacheFile() {
  return {"cache",
          [](const std::string& path) {
            CacheOptions options;
            options.store_gradients = path.find("gradients") != std::string::npos;
            CachedField cache(SeedField(), kFingerprint, options);
            cache.Load(path);
            for (const CachedSample& s : cache.Samples()) {
              if (!Finite(s.pose) || !std::isfinite(s.phi)) return std::string("a non-finite sample");
              if (!(s.pose.theta_deg >= 0.0 && s.pose.theta_deg < 360.0)) return std::string("theta not in [0, 360)");
              if (s.has_gradient && !Finite(s.gradient)) return std::string("a non-finite gradient");
            }
            return std::string();
          },
          "", FixChecksum};
}

fuzz::Target GridFile() {
  return {"grid",
          [](const std::string& path) {
            const GridOptions options = SeedGridOptions();
            const SampledGrid grid = SampledGrid::Load(path, kFingerprint, options);
            for (int h = 0; h < options.headings; ++h) {
              for (int j = 0; j < options.rows; ++j) {
                for (int i = 0; i < options.columns; ++i) {
                  if (!std::isfinite(grid.Node(i, j, h))) return std::string("a non-finite node");
                }
              }
            }
            if (!std::isfinite(grid.Value({grid.NodeX(1), grid.NodeY(0), 45.0}).phi)) {
              return std::string("a non-finite interpolated value");
            }
            return std::string();
          },
          "", FixChecksum};
}

fuzz::Target GlobalSurrogateFile() {
  return {"global_surrogate",
          [](const std::string& path) {
            const GlobalSurrogate g = GlobalSurrogate::Load(path, kFingerprint);
            const Bounds& b = g.FittedBounds();
            // Value is never NaN (global_surrogate.h), inside the box or out.
            for (const Pose& p : {Pose{0.5 * (b.xmin + b.xmax), 0.5 * (b.ymin + b.ymax), 10.0},
                                  Pose{b.xmin, b.ymax, 359.0}, Pose{1e6, -1e6, 0.0}}) {
              const FieldGradient v = g.Gradient(p);
              if (!std::isfinite(g.Value(p).phi) || !std::isfinite(v.phi) || !Finite(v.gradient)) {
                return std::string("a non-finite value or gradient");
              }
            }
            return std::string();
          },
          "", FixChecksum};
}

GF_FUZZ_TESTS(CacheFile, CacheFile, kCases)
GF_FUZZ_TESTS(GridFile, GridFile, 3 * kCases)
GF_FUZZ_TESTS(GlobalSurrogateFile, GlobalSurrogateFile, 3 * kCases)

// Writes the container seeds with the library (their layout is its own):
//   guidefield_lib_tests --gtest_also_run_disabled_tests
//       --gtest_filter=FuzzCorpus.DISABLED_WriteContainerSeeds
// The other seeds come from tests/fuzz/make_seeds.py.
TEST(FuzzCorpus, DISABLED_WriteContainerSeeds) {
  const std::string corpus = GF_FUZZ_CORPUS;
  for (const char* folder : {"cache", "grid", "global_surrogate"}) std::filesystem::create_directories(corpus + "/" + folder);
  const FormulaField& field = SeedField();
  const std::vector<Pose> poses = {{0.1, 0.2, 0.0}, {0.5, 0.25, 90.0}, {0.9, 0.4, 359.5}, {0.3, 0.1, 180.0}};

  CachedField values(field, kFingerprint);
  for (const Pose& p : poses) values.Value(p);
  values.Save(corpus + "/cache/values.gfcache");
  CacheOptions with_gradients;
  with_gradients.store_gradients = true;
  CachedField gradients(field, kFingerprint, with_gradients);
  for (const Pose& p : poses) gradients.Value(p);
  gradients.Insert({0.7, 0.7, 45.0}, 0.3);  // one sample without a gradient
  gradients.Save(corpus + "/cache/gradients.gfcache");

  SampledGrid(field, Bounds{0.0, 0.0, 1.0, 0.5}, SeedGridOptions(), kFingerprint).Save(corpus + "/grid/grid.gfgrid");

  // Two levels over a 0.6 × 0.6 m box (level 1 refined where the bump is).
  std::vector<CachedSample> samples;
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) {
      for (double theta : {0.0, 120.0, 240.0}) {
        const Pose p{0.6 * (i + 0.5) / 8.0, 0.6 * (j + 0.5) / 8.0, theta};
        const double bump = std::exp(-40.0 * ((p.x_m - 0.5) * (p.x_m - 0.5) + (p.y_m - 0.1) * (p.y_m - 0.1)));
        samples.emplace_back(p, field.Value(p).phi + 0.2 * bump);
      }
    }
  }
  GlobalSurrogateOptions options;
  options.coarse = {0.6, 90.0};
  options.max_levels = 2;
  options.tolerance = 1e-3;
  GlobalSurrogate::Fit(samples, Bounds{0.0, 0.0, 0.6, 0.6}, options, kFingerprint)
      .Save(corpus + "/global_surrogate/two_levels.gfspline");
  // Every seed written is a valid file of its loader (what the corpus check needs).
  CachedField reread(field, kFingerprint);
  reread.Load(corpus + "/cache/values.gfcache");  // throws on a file it refuses
  EXPECT_EQ(reread.Size(), poses.size());
  for (const char* file : {"/cache/gradients.gfcache", "/grid/grid.gfgrid", "/global_surrogate/two_levels.gfspline"}) {
    EXPECT_GT(std::filesystem::file_size(corpus + file), 0u) << file;
  }
}

}  // namespace
}  // namespace gf
