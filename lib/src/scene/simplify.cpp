// OpenMesh 9 headers trip -Wmaybe-uninitialized inside std::vector when
// inlined; the warning is theirs.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "guidefield/scene/simplify.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <nlohmann/json.hpp>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Geometry/QuadricT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModBaseT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalDeviationT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>

#include "guidefield/core/error.h"
#include "guidefield/core/units.h"
#include "internal/check.h"
#include "internal/openmesh_quiet.h"
#include "internal/statistics.h"

namespace gf {
namespace {

using OMesh = OpenMesh::TriMesh_ArrayKernelT<>;
using Quadric = OpenMesh::Geometry::QuadricT<double>;

// A vertex's error bound (metres): a fraction of the pixel footprint at its
// distance from the nearest eye position.
struct FootprintBound {
  Bounds bounds;
  double eye_z_m, pixel_angle_rad, fraction, min_error_m;
  double max_edge_pixels;  // 0: edges unbounded
  // Metres from p to the nearest eye position.
  double EyeDistance(const OMesh::Point& p) const {
    const double dx = std::max({bounds.xmin - p[0], 0.0, p[0] - bounds.xmax});
    const double dy = std::max({bounds.ymin - p[1], 0.0, p[1] - bounds.ymax});
    const double dz = p[2] - eye_z_m;
    return std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  double operator()(const OMesh::Point& p) const {
    return std::max(min_error_m, fraction * pixel_angle_rad * EyeDistance(p));
  }
  // The longest edge allowed with its midpoint at `midpoint`, metres.
  double MaxEdge(const OMesh::Point& midpoint) const {
    return std::max(min_error_m, max_edge_pixels * pixel_angle_rad * EyeDistance(midpoint));
  }
};

// Collapse priority: the quadric error of the kept vertex over its squared
// bound; a collapse beyond the bound is illegal. The quadric of a vertex is
// the sum, unweighted, of (n·p + d)² over the planes of the original faces
// merged into it, so its square root bounds the distance to each of them.
template <class MeshT>
class ModFootprintQuadricT : public OpenMesh::Decimater::ModBaseT<MeshT> {
 public:
  DECIMATING_MODULE(ModFootprintQuadricT, MeshT, FootprintQuadric);

  explicit ModFootprintQuadricT(MeshT& mesh) : Base(mesh, false) { Base::mesh().add_property(quadrics_); }
  ~ModFootprintQuadricT() override { Base::mesh().remove_property(quadrics_); }

  void SetBound(const FootprintBound& bound) { bound_ = bound; }

  void initialize() override {
    MeshT& m = Base::mesh();
    for (const auto vh : m.vertices()) m.property(quadrics_, vh).clear();
    for (const auto fh : m.faces()) {
      OpenMesh::Vec3d corner[3];
      int i = 0;
      for (const auto vh : m.fv_range(fh)) corner[i++] = OpenMesh::vector_cast<OpenMesh::Vec3d>(m.point(vh));
      OpenMesh::Vec3d n = (corner[1] - corner[0]) % (corner[2] - corner[0]);
      const double length = n.norm();
      if (!(length > 0.0)) continue;
      n /= length;
      const Quadric plane(n[0], n[1], n[2], -(corner[0] | n));
      for (const auto vh : m.fv_range(fh)) m.property(quadrics_, vh) += plane;
    }
    // A border edge keeps its place: the plane through it perpendicular to
    // its face.
    for (const auto heh : m.halfedges()) {
      if (!m.is_boundary(heh)) continue;
      const auto face = m.face_handle(m.opposite_halfedge_handle(heh));
      const OpenMesh::Vec3d a = OpenMesh::vector_cast<OpenMesh::Vec3d>(m.point(m.from_vertex_handle(heh)));
      const OpenMesh::Vec3d b = OpenMesh::vector_cast<OpenMesh::Vec3d>(m.point(m.to_vertex_handle(heh)));
      const OpenMesh::Vec3d face_normal = OpenMesh::vector_cast<OpenMesh::Vec3d>(m.calc_face_normal(face));
      OpenMesh::Vec3d n = (b - a) % face_normal;
      const double length = n.norm();
      if (!(length > 0.0)) continue;
      n /= length;
      const Quadric plane(n[0], n[1], n[2], -(a | n));
      m.property(quadrics_, m.from_vertex_handle(heh)) += plane;
      m.property(quadrics_, m.to_vertex_handle(heh)) += plane;
    }
  }

  float collapse_priority(const CollapseInfo& ci) override {
    Quadric q = Base::mesh().property(quadrics_, ci.v0);
    q += Base::mesh().property(quadrics_, ci.v1);
    const double error2 = std::max(q(OpenMesh::vector_cast<OpenMesh::Vec3d>(ci.p1)), 0.0);
    const double bound = bound_(ci.p1);
    const double relative = error2 / (bound * bound);
    if (relative > 1.0) return float(Base::ILLEGAL_COLLAPSE);
    // The new edges (v0's neighbours to the kept vertex) within their bound.
    if (bound_.max_edge_pixels > 0.0) {
      for (const auto neighbour : Base::mesh().vv_range(ci.v0)) {
        if (neighbour == ci.v1) continue;
        const OMesh::Point& far_end = Base::mesh().point(neighbour);
        const double length = (far_end - ci.p1).norm();
        if (length > bound_.MaxEdge(0.5f * (far_end + ci.p1))) return float(Base::ILLEGAL_COLLAPSE);
      }
    }
    return relative <= 1.0 ? static_cast<float>(relative) : float(Base::ILLEGAL_COLLAPSE);
  }

  void postprocess_collapse(const CollapseInfo& ci) override {
    Base::mesh().property(quadrics_, ci.v1) += Base::mesh().property(quadrics_, ci.v0);
  }

 private:
  OpenMesh::VPropHandleT<Quadric> quadrics_;
  FootprintBound bound_{};
};

}  // namespace

void SimplifyOptions::Validate(const std::string& context) const {
  if (!(footprint_fraction > 0.0 && footprint_fraction <= 10.0)) {
    throw InputError(context + ": footprint fraction must be in (0, 10] pixels");
  }
  if (!(max_normal_deviation_deg > 0.0 && max_normal_deviation_deg <= 90.0)) {
    throw InputError(context + ": normal deviation must be in (0, 90] degrees");
  }
  if (!(max_edge_pixels == 0.0 || (max_edge_pixels >= 1.0 && max_edge_pixels <= 1e4))) {
    throw InputError(context + ": longest edge must be 0 (unbounded) or in [1, 10000] pixels");
  }
  if (!(min_error_m > 0.0 && min_error_m <= 1.0)) {
    throw InputError(context + ": smallest error bound must be in (0, 1] m");
  }
}

double CentralPixelAngle(const ViewSettings& view) {
  const double half = std::tan(0.5 * DegreesToRadians(view.fov_deg));
  // Half-extent of the image plane at distance 1 along x.
  const double half_x = view.fov_axis == FovAxis::kHorizontal ? half : half * view.width / view.height;
  return 2.0 * half_x / view.width;  // the central pixel's width over distance 1
}

Mesh SimplifyForField(const Scene& scene, const SimplifyOptions& options, SimplifyReport* report) {
  options.Validate("simplify");
  const Mesh& mesh = scene.GetMesh();
  OMesh om;
  std::vector<OMesh::VertexHandle> handles;
  handles.reserve(mesh.VertexCount());
  for (const glm::vec3& v : mesh.Vertices()) handles.push_back(om.add_vertex(OMesh::Point(v.x, v.y, v.z)));
  // A face OpenMesh cannot add (it would make an edge non-manifold) is kept
  // as it is, outside the decimation.
  const QuietOpenMesh quiet;
  std::vector<glm::uvec3> kept_as_is;
  for (const glm::uvec3& t : mesh.Triangles()) {
    if (!om.add_face(handles[t[0]], handles[t[1]], handles[t[2]]).is_valid()) kept_as_is.push_back(t);
  }

  const SceneSettings& settings = scene.Settings();
  const FootprintBound bound{settings.bounds,          settings.eye_height_m, CentralPixelAngle(settings.view),
                             options.footprint_fraction, options.min_error_m, options.max_edge_pixels};
  // The normal modules need face normals (else they compute them, saying so).
  om.request_face_normals();
  om.update_face_normals();
  {
    OpenMesh::Decimater::DecimaterT<OMesh> decimater(om);
    typename ModFootprintQuadricT<OMesh>::Handle footprint;
    OpenMesh::Decimater::ModNormalFlippingT<OMesh>::Handle flipping;
    OpenMesh::Decimater::ModNormalDeviationT<OMesh>::Handle deviation;
    decimater.add(footprint);
    decimater.add(flipping);
    decimater.add(deviation);
    decimater.module(footprint).SetBound(bound);
    decimater.module(deviation).set_normal_deviation(static_cast<float>(options.max_normal_deviation_deg));
    decimater.module(flipping).set_max_normal_deviation(static_cast<float>(options.max_normal_deviation_deg));
    GF_CHECK(decimater.initialize());
    decimater.decimate();
    // While the decimater holds the status flags that say what it deleted.
    om.garbage_collection();
  }

  // Back to a Mesh: the surviving vertices, then the faces, then the faces
  // that were kept as they are (their vertices are the original ones).
  std::vector<glm::vec3> vertices;
  std::vector<glm::uvec3> triangles;
  vertices.reserve(om.n_vertices());
  for (const auto vh : om.vertices()) {
    const OMesh::Point& p = om.point(vh);
    vertices.emplace_back(p[0], p[1], p[2]);
  }
  triangles.reserve(om.n_faces() + kept_as_is.size());
  for (const auto fh : om.faces()) {
    glm::uvec3 t(0u);
    int i = 0;
    for (const auto vh : om.fv_ccw_range(fh)) t[i++] = static_cast<unsigned>(vh.idx());
    triangles.push_back(t);
  }
  if (!kept_as_is.empty()) {
    std::vector<unsigned> remap(mesh.VertexCount(), ~0u);
    for (const glm::uvec3& t : kept_as_is) {
      glm::uvec3 out;
      for (int c = 0; c < 3; ++c) {
        if (remap[t[c]] == ~0u) {
          remap[t[c]] = static_cast<unsigned>(vertices.size());
          vertices.push_back(mesh.Vertices()[t[c]]);
        }
        out[c] = remap[t[c]];
      }
      triangles.push_back(out);
    }
  }
  if (report) {
    report->faces_before = mesh.FaceCount();
    report->vertices_before = mesh.VertexCount();
    report->faces_after = triangles.size();
    report->vertices_after = vertices.size();
    report->pixel_angle_rad = bound.pixel_angle_rad;
    std::vector<double> bounds;
    bounds.reserve(mesh.VertexCount());
    for (const glm::vec3& v : mesh.Vertices()) bounds.push_back(bound(OMesh::Point(v.x, v.y, v.z)));
    if (!bounds.empty()) report->nearest_error_bound_m = *std::min_element(bounds.begin(), bounds.end());
    report->median_error_bound_m = stats::Median(std::move(bounds), 0.0);
  }
  return Mesh::FromTriangles(std::move(vertices), std::move(triangles), "simplified mesh");
}

std::string SimplificationJson(const SimplifyOptions& options, const SimplifyReport& report) {
  nlohmann::ordered_json j;
  j["footprint_fraction"] = options.footprint_fraction;
  j["max_normal_deviation_deg"] = options.max_normal_deviation_deg;
  j["min_error_m"] = options.min_error_m;
  j["max_edge_pixels"] = options.max_edge_pixels;
  j["pixel_angle_rad"] = report.pixel_angle_rad;
  j["faces_before"] = report.faces_before;
  j["faces_after"] = report.faces_after;
  j["nearest_error_bound_m"] = report.nearest_error_bound_m;
  j["median_error_bound_m"] = report.median_error_bound_m;
  return j.dump();
}

}  // namespace gf
