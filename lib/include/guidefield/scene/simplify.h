// guidefield — a mesh no finer than the field's view can resolve from where
// the visitor walks.
//
// Φ is a mean over the pixels of a view W × H (Eq. 3). A surface detail
// smaller than a pixel's footprint changes which face a ray hits but hardly
// which quality it scores; a reconstruction with millions of faces spends
// its memory and its ray casts on such detail. SimplifyForField collapses
// edges (OpenMesh's decimater: Garland and Heckbert's quadrics, "Surface
// Simplification Using Quadric Error Metrics", SIGGRAPH 1997) as long as
//  - every vertex stays within `footprint_fraction` of a pixel's footprint of
//    the planes of the original faces around it (the quadric is the sum of
//    squared distances to those planes, unweighted, so it bounds the largest),
//    where the footprint of a point p is d(p)·α, d(p) its distance (metres) to
//    the nearest eye position (the walkable bounds at eye height) and α the
//    angle (radians) of the view's central pixel, the largest;
//  - no face normal turns by more than `max_normal_deviation_deg` (Eq. 2
//    scores the angle between the normal and the camera ray), nor flips;
//  - no edge grows longer than `max_edge_pixels` footprints (at its midpoint);
//  - mesh borders keep their place (a plane through each border edge,
//    perpendicular to its face, joins the quadrics).
// The simplified mesh is for the field: Φ, its gradients and the planners.
// Rendering for a visitor keeps the full mesh.
#pragma once

#include <cstddef>
#include <string>

#include "guidefield/scene/mesh.h"
#include "guidefield/scene/scene.h"

namespace gf {

struct SimplifyOptions {
  // Largest geometric error, as a fraction of the pixel footprint (0, 10].
  double footprint_fraction = 0.5;
  // Largest turn of a face normal, degrees, (0, 90].
  double max_normal_deviation_deg = 10.0;
  // Longest edge, in pixel footprints at its midpoint; 0: unbounded. Which
  // camera sees a face is decided at its centre (Sect. 3.3), so a face much
  // larger than a pixel is seen or unseen as a whole: this keeps that
  // decision within a few pixels of where the full mesh makes it. 16: on
  // the 5 M-face town of docs/performance.md it cut |ΔΦ| from 2.4e-3 to
  // 1.7e-4 for 62 % of the faces instead of 27 %.
  double max_edge_pixels = 16.0;
  // No error bound is smaller than this (metres, > 0): a surface touching
  // the eye's positions would otherwise keep every face.
  double min_error_m = 1e-4;

  // Throws InputError naming `context` if a value is out of range.
  void Validate(const std::string& context) const;
};

struct SimplifyReport {
  std::size_t faces_before = 0, faces_after = 0;
  std::size_t vertices_before = 0, vertices_after = 0;
  double pixel_angle_rad = 0.0;          // α, the central pixel's angle
  double nearest_error_bound_m = 0.0;    // the smallest bound any vertex had
  double median_error_bound_m = 0.0;     // over the original vertices
};

// The largest angle (radians) a pixel of `view` spans: the central one.
double CentralPixelAngle(const ViewSettings& view);

// The simplified mesh of `scene` for its view, eye height and bounds.
// Deterministic: the same mesh for the same input. Throws InputError if
// `options` are out of range.
Mesh SimplifyForField(const Scene& scene, const SimplifyOptions& options, SimplifyReport* report = nullptr);

// The options and report as one JSON object (as scene.json's
// "simplification" keeps it).
std::string SimplificationJson(const SimplifyOptions& options, const SimplifyReport& report);

}  // namespace gf
