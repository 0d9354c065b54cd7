// guidefield — Φ_c against the true image error (see truth_study.h).
#include "guidefield/study/truth_study.h"

#include "guidefield/core/units.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "guidefield/core/error.h"
#include "guidefield/study/rank_statistics.h"
#include "guidefield/viz/chart.h"
#include "internal/check.h"
#include "internal/files.h"
#include "internal/number.h"
#include "internal/progress_reporter.h"

namespace gf {
namespace {

// The heading of a general camera's view direction in the floor plane, degrees.
Pose CameraPose(const Camera& camera) {
  glm::dvec3 forward(1.0, 0.0, 0.0);
  if (camera.model == CameraModel::kPinhole) {
    // The third row of R is the optical axis in world coordinates.
    forward = {camera.world_to_camera[0][2], camera.world_to_camera[1][2], camera.world_to_camera[2][2]};
  }
  const double theta = std::atan2(forward.y, forward.x) * 180.0 / 3.14159265358979323846;
  return Pose{camera.position.x, camera.position.y, WrapDegrees(theta)};
}

double ErrorOf(const TruthRow& row, int error) {
  return error == 0 ? row.error.mean_absolute_error : row.error.ncc_error.value_or(0.0);
}
bool HasError(const TruthRow& row, int error) { return row.used && (error == 0 || row.error.ncc_error.has_value()); }
double PhiOf(const TruthRow& row, int metric) { return metric == 0 ? row.phi_eq1 : row.phi_eq2; }

TruthStatistics Statistics(const std::vector<TruthRow>& rows, int metric, int error, int steps) {
  TruthStatistics s;
  std::vector<double> phi, e;
  for (const TruthRow& row : rows) {
    if (!HasError(row, error)) continue;
    phi.push_back(PhiOf(row, metric));
    e.push_back(ErrorOf(row, error));
  }
  if (phi.size() >= 2) s.spearman_pooled = SpearmanRho(phi, e);
  if (!phi.empty()) s.sparsification = Sparsification(phi, e, steps);

  // Per view: rows are grouped by view index (consecutive).
  double rho_sum = 0.0;
  std::size_t beats = 0, ties = 0;
  for (std::size_t first = 0; first < rows.size();) {
    std::size_t end = first;
    while (end < rows.size() && rows[end].view == rows[first].view) ++end;
    std::vector<double> view_phi, view_e;
    const TruthRow *argmin = nullptr, *nearest = nullptr, *best = nullptr;
    for (std::size_t r = first; r < end; ++r) {
      const TruthRow& row = rows[r];
      if ((metric == 0 ? row.argmin_eq1 : row.argmin_eq2)) argmin = &row;
      if (row.nearest) nearest = &row;
      if (!HasError(row, error)) continue;
      view_phi.push_back(PhiOf(row, metric));
      view_e.push_back(ErrorOf(row, error));
      if (best == nullptr || ErrorOf(row, error) < ErrorOf(*best, error)) best = &row;
    }
    if (view_phi.size() >= 3) {
      if (const std::optional<double> rho = SpearmanRho(view_phi, view_e)) {
        rho_sum += *rho;
        ++s.views_with_spearman;
      }
    }
    if (argmin && nearest && best && HasError(*argmin, error) && HasError(*nearest, error)) {
      ++s.views;
      const double ea = ErrorOf(*argmin, error), en = ErrorOf(*nearest, error);
      if (argmin == nearest || ea == en) {
        ++ties;
      } else if (ea < en) {
        ++beats;
      }
      s.mean_error_argmin += ea;
      s.mean_error_nearest += en;
      s.mean_error_best += ErrorOf(*best, error);
    }
    first = end;
  }
  if (s.views_with_spearman > 0) s.spearman_within_view = rho_sum / static_cast<double>(s.views_with_spearman);
  if (s.views > 0) {
    const double n = static_cast<double>(s.views);
    s.argmin_beats_nearest = static_cast<double>(beats) / n;
    s.argmin_ties_nearest = static_cast<double>(ties) / n;
    s.mean_error_argmin /= n;
    s.mean_error_nearest /= n;
    s.mean_error_best /= n;
  }
  return s;
}

nlohmann::ordered_json OptionalJson(const std::optional<double>& value) {
  return value ? nlohmann::ordered_json(*value) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json StatisticsJson(const TruthStatistics& s) {
  nlohmann::ordered_json j;
  j["spearman_pooled"] = OptionalJson(s.spearman_pooled);
  j["spearman_within_pose"] = OptionalJson(s.spearman_within_view);
  j["poses_with_spearman"] = s.views_with_spearman;
  j["ause"] = s.sparsification.ause;
  j["sparsification"] = {{"fraction_removed", s.sparsification.fraction_removed},
                         {"by_phi", s.sparsification.predicted},
                         {"oracle", s.sparsification.oracle}};
  j["argmin_beats_nearest"] = s.argmin_beats_nearest;
  j["argmin_ties_nearest"] = s.argmin_ties_nearest;
  j["mean_error_argmin"] = s.mean_error_argmin;
  j["mean_error_nearest"] = s.mean_error_nearest;
  j["mean_error_best"] = s.mean_error_best;
  j["argmin_over_best"] = s.mean_error_best > 0.0 ? s.mean_error_argmin / s.mean_error_best : 1.0;
  j["poses"] = s.views;
  return j;
}

// A gnuplot script's terminals: SVG and PNG of the same plot, no enhanced
// text (underscores stay underscores).
std::string Terminals(const std::string& name, const std::string& plot) {
  return "set terminal svg size 900,560 dynamic noenhanced font 'Helvetica,13'\nset output '" + name + ".svg'\n" + plot +
         "\nset terminal pngcairo size 900,560 noenhanced font 'Helvetica,12'\nset output '" + name + ".png'\nreplot\n";
}

}  // namespace

void TruthOptions::Validate(const std::string& context) const {
  if (width < 8 || width > 4096 || height < 8 || height > 4096) {
    throw InputError(context + ": image size must be in [8, 4096] x [8, 4096], got " + std::to_string(width) + " x " +
                     std::to_string(height));
  }
  if (supersample < 1 || supersample > 8) throw InputError(context + ": supersample must be in [1, 8]");
  RequireImageSize(static_cast<long long>(width) * supersample, static_cast<long long>(height) * supersample,
                   context + ": image size times supersample");
  if (patch_size < 2 || patch_size > std::min(width, height)) {
    throw InputError(context + ": patch size must be in [2, " + std::to_string(std::min(width, height)) + "]");
  }
  if (!(min_coverage >= 0.0 && min_coverage <= 1.0)) throw InputError(context + ": min coverage must be in [0, 1]");
  if (sparsification_steps < 2 || sparsification_steps > 1000) {
    throw InputError(context + ": sparsification steps must be in [2, 1000]");
  }
}

TruthJudge::TruthJudge(const Scene& scene, std::vector<Photo> photos, const TruthScene* truth,
                       const TruthOptions& options)
    : scene_(scene), truth_(truth), options_(options) {
  options_.Validate(scene.Source());
  FieldOptions field = FieldOptions::FromScene(scene);
  field.view.width = options_.width;
  field.view.height = options_.height;
  field.threads = 1;  // views run in parallel instead
  field.metric = Metric::kUlr;
  eq1_ = std::make_unique<FieldEvaluator>(scene, field);
  field.metric = Metric::kProposed;
  eq2_ = eq1_->WithOptions(field);
  if (truth_) truth_raycaster_ = std::make_unique<Raycaster>(truth_->mesh);
  renderer_ = std::make_unique<TextureRenderer>(scene, eq1_->GetRaycaster(), std::move(photos), options_.photo_size);
}

TruthJudge::~TruthJudge() = default;

RenderedView TruthJudge::RenderTexture(const Camera& camera, int texture, int width, int height) const {
  return renderer_->Render(MakeCameraRays(camera, width, height), texture);
}

RenderedView TruthJudge::RenderTruth(const Camera& camera, int width, int height, int supersample) const {
  if (!truth_) throw InputError(scene_.Source() + ": no truth scene to render");
  return RenderTrueView(*truth_raycaster_, truth_->mesh, truth_->albedo, camera, width, height, supersample);
}

std::vector<TruthRow> TruthJudge::JudgeView(const Camera& camera, const RenderedView* true_view,
                                            int excluded_texture, bool truth_where_mesh) const {
  const int w = true_view ? true_view->width : options_.width;
  const int h = true_view ? true_view->height : options_.height;
  const CameraRays rays = MakeCameraRays(camera, w, h);
  const std::size_t pixels = static_cast<std::size_t>(w) * h;
  std::vector<std::uint32_t> face_ids(pixels, kNoHit);
  std::vector<float> distances(pixels, 0.0f);
  eq1_->GetRaycaster().CastRays(rays, 0, Raycaster::TileRows(h), face_ids.data(), distances.data());
  FieldEvaluator::Workspace workspace;
  FieldSample eq1, eq2;
  eq1_->EvaluateCast(rays.eye, face_ids.data(), pixels, workspace, &eq1);
  eq2_->EvaluateCast(rays.eye, face_ids.data(), pixels, workspace, &eq2);
  RenderedView rendered_truth;
  if (true_view == nullptr) {
    rendered_truth = RenderTruth(camera, w, h, options_.supersample);
    true_view = &rendered_truth;
  }
  GF_CHECK(true_view->width == w && true_view->height == h);
  RenderedView masked_truth;
  if (truth_where_mesh) {
    masked_truth = *true_view;
    for (std::size_t p = 0; p < pixels; ++p) {
      if (face_ids[p] == kNoHit) masked_truth.state[p] = PixelState::kBackground;
    }
    true_view = &masked_truth;
  }
  std::size_t truth_pixels = 0;
  for (PixelState state : true_view->state) truth_pixels += state == PixelState::kTextured ? 1 : 0;

  const std::size_t cameras = scene_.Cameras().size();
  // argmin and nearest over the textures judged (a held-out photo's own
  // camera is not one of them).
  int argmin1 = -1, argmin2 = -1, nearest = -1;
  double nearest_distance = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < cameras; ++c) {
    const int ci = static_cast<int>(c);
    if (ci == excluded_texture) continue;
    if (argmin1 < 0 || eq1.per_texture[c] < eq1.per_texture[static_cast<std::size_t>(argmin1)]) argmin1 = ci;
    if (argmin2 < 0 || eq2.per_texture[c] < eq2.per_texture[static_cast<std::size_t>(argmin2)]) argmin2 = ci;
    const glm::dvec3 d = scene_.Cameras()[c].position - rays.eye;
    if (glm::dot(d, d) < nearest_distance) nearest_distance = glm::dot(d, d), nearest = ci;
  }
  std::vector<TruthRow> rows;
  RenderedView view;
  for (std::size_t c = 0; c < cameras; ++c) {
    const int ci = static_cast<int>(c);
    if (ci == excluded_texture) continue;
    renderer_->Texture(rays, face_ids.data(), distances.data(), ci, &view);
    TruthRow row;
    row.pose = CameraPose(camera);
    row.texture = ci;
    row.phi_eq1 = eq1.per_texture[c];
    row.phi_eq2 = eq2.per_texture[c];
    row.error = CompareViews(view, *true_view, options_.patch_size);
    row.argmin_eq1 = ci == argmin1;
    row.argmin_eq2 = ci == argmin2;
    row.nearest = ci == nearest;
    row.coverage = truth_pixels ? static_cast<double>(row.error.pixels) / static_cast<double>(truth_pixels) : 0.0;
    row.used = row.coverage >= options_.min_coverage && row.error.pixels > 0;
    rows.push_back(row);
  }
  return rows;
}

std::optional<ImageError> TruthJudge::WalkError(const Pose& pose, int texture, int width, int height,
                                            int supersample) const {
  const SceneSettings& st = scene_.Settings();
  ViewSettings view = st.view;
  view.width = width;
  view.height = height;
  const Camera camera = PoseCamera(pose, st.eye_height_m, view);
  const RenderedView rendered = renderer_->Render(MakeCameraRays(camera, width, height), texture);
  const RenderedView truth = RenderTruth(camera, width, height, supersample);
  const ImageError e = CompareViews(rendered, truth, options_.patch_size);
  if (e.pixels == 0 || e.coverage < options_.min_coverage) return std::nullopt;
  return e;
}

std::vector<TruthRow> RunTruthStudy(const TruthJudge& judge, const std::vector<Pose>& poses,
                                    const std::vector<double>& times_s, bool leave_one_out) {
  if (!times_s.empty() && times_s.size() != poses.size()) {
    throw InputError("truth study: " + std::to_string(times_s.size()) + " times for " + std::to_string(poses.size()) +
                     " poses");
  }
  const Scene& scene = judge.GetScene();
  ViewSettings view = scene.Settings().view;
  view.width = judge.Options().width;
  view.height = judge.Options().height;
  std::vector<std::vector<TruthRow>> per_view(poses.size());
  ProgressReporter progress(judge.Options().progress, "views", poses.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, poses.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t v = r.begin(); v < r.end(); ++v) {
      const Camera camera = PoseCamera(poses[v], scene.Settings().eye_height_m, view);
      int held_out = -1;
      if (leave_one_out) {
        for (std::size_t c = 0; c < scene.Cameras().size(); ++c) {
          if (glm::length(scene.Cameras()[c].position - camera.position) < 0.01) held_out = static_cast<int>(c);
        }
      }
      per_view[v] = judge.JudgeView(camera, nullptr, held_out);
      for (TruthRow& row : per_view[v]) {
        row.view = static_cast<int>(v);
        row.pose = poses[v];
        row.t_s = times_s.empty() ? -1.0 : times_s[v];
        row.timed = !times_s.empty();
      }
      progress.Advance();
    }
  });
  progress.Finish();
  std::vector<TruthRow> rows;
  for (auto& v : per_view) rows.insert(rows.end(), v.begin(), v.end());
  return rows;
}

TimedPoses ReadTrajectoryPoses(const std::string& path) {
  const std::string text = ReadTextFile(path);
  std::istringstream in(text);
  std::string line;
  int number = 0;
  const auto split = [](const std::string& l) {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream fs(l);
    while (std::getline(fs, field, ',')) {
      const std::size_t a = field.find_first_not_of(" \t\r"), b = field.find_last_not_of(" \t\r");
      fields.push_back(a == std::string::npos ? std::string() : field.substr(a, b - a + 1));
    }
    return fields;
  };
  if (!std::getline(in, line)) throw InputError(path + ": empty file (expected a header naming t, x, y, theta)");
  ++number;
  const std::vector<std::string> header = split(line);
  int columns[4] = {-1, -1, -1, -1};
  const char* names[4] = {"t", "x", "y", "theta"};
  for (std::size_t c = 0; c < header.size(); ++c) {
    for (int k = 0; k < 4; ++k) {
      if (header[c] == names[k] && columns[k] < 0) columns[k] = static_cast<int>(c);
    }
  }
  for (int k = 0; k < 4; ++k) {
    if (columns[k] < 0) throw InputError(path + ":1: no '" + names[k] + "' column in the header");
  }
  TimedPoses result;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> fields = split(line);
    double values[4];
    for (int k = 0; k < 4; ++k) {
      const std::size_t c = static_cast<std::size_t>(columns[k]);
      if (c >= fields.size() || ParseDouble(fields[c], &values[k]) != NumberStatus::kOk) {
        throw InputError(path + ":" + std::to_string(number) + ": " + names[k] + " is not a finite number");
      }
    }
    if (!(WithinCoordinateLimit(values[1]) && WithinCoordinateLimit(values[2]))) {
      throw InputError(path + ":" + std::to_string(number) + ": x, y beyond 1e6 m (the coordinate limit)");
    }
    result.times_s.push_back(values[0]);
    result.poses.push_back(Pose{values[1], values[2], values[3]});
  }
  if (result.poses.empty()) throw InputError(path + ": no rows");
  return result;
}

TruthSummary SummarizeTruth(std::vector<TruthRow>& rows, const TruthOptions& options) {
  TruthSummary summary;
  summary.rows = rows.size();
  int last_view = std::numeric_limits<int>::min();
  for (TruthRow& row : rows) {
    row.used = row.error.pixels > 0 && row.coverage >= options.min_coverage;
    summary.used_rows += row.used ? 1 : 0;
    summary.mean_coverage += row.coverage;
    if (row.view != last_view) ++summary.views, last_view = row.view;
  }
  if (!rows.empty()) summary.mean_coverage /= static_cast<double>(rows.size());
  for (int metric = 0; metric < 2; ++metric) {
    for (int error = 0; error < 2; ++error) {
      summary.statistics[metric][error] = Statistics(rows, metric, error, options.sparsification_steps);
    }
  }
  return summary;
}

void WriteTruthStudy(const std::string& directory, const std::vector<TruthRow>& rows, const TruthSummary& summary,
                     const TruthOptions& options, const std::string& extra_json) {
  MakeDirectories(directory);
  std::ostringstream csv;
  csv.precision(9);
  csv << "view,label,t,x,y,theta,texture,phi_eq1,phi_eq2,mae,ncc_error,coverage,argmin_eq1,argmin_eq2,nearest,used\n";
  for (const TruthRow& r : rows) {
    std::string label = r.label;  // a CSV field: commas would shift the columns the charts read
    for (char& c : label) c = c == ',' ? ';' : c;
    csv << r.view << ',' << label << ',' << r.t_s << ',' << r.pose.x_m << ',' << r.pose.y_m << ','
        << r.pose.theta_deg << ',' << r.texture << ',' << r.phi_eq1 << ',' << r.phi_eq2 << ','
        << r.error.mean_absolute_error << ',';
    if (r.error.ncc_error) csv << *r.error.ncc_error;
    csv << ',' << r.coverage << ',' << r.argmin_eq1 << ',' << r.argmin_eq2 << ',' << r.nearest << ','
        << r.used << '\n';
  }
  WriteFileAtomically(directory + "/truth.csv", csv.str());

  nlohmann::ordered_json j;
  j["poses"] = summary.views;
  j["rows"] = summary.rows;
  j["used_rows"] = summary.used_rows;
  j["mean_coverage"] = summary.mean_coverage;
  j["width"] = options.width;
  j["height"] = options.height;
  j["supersample"] = options.supersample;
  j["patch_size"] = options.patch_size;
  j["min_coverage"] = options.min_coverage;
  j["error_units"] = "mae: mean absolute error in linear RGB [0, 1]; ncc: mean 1 - NCC over patches [0, 2]";
  const char* metric_keys[2] = {"eq1", "eq2"};
  const char* metric_names[2] = {"ulr (Eq. 1)", "proposed (Eq. 2)"};
  for (int m = 0; m < 2; ++m) {
    j[metric_keys[m]]["metric"] = metric_names[m];
    j[metric_keys[m]]["mae"] = StatisticsJson(summary.statistics[m][0]);
    j[metric_keys[m]]["ncc"] = StatisticsJson(summary.statistics[m][1]);
  }
  const nlohmann::ordered_json extra = nlohmann::ordered_json::parse(extra_json);
  for (auto it = extra.begin(); it != extra.end(); ++it) j[it.key()] = it.value();
  WriteFileAtomically(directory + "/summary.json", j.dump(2) + "\n");

  // Sparsification curves, both metrics, MAE.
  std::ostringstream curves;
  curves.precision(9);
  curves << "fraction_removed,eq1_by_phi,eq1_oracle,eq2_by_phi,eq2_oracle\n";
  const SparsificationCurve& c1 = summary.statistics[0][0].sparsification;
  const SparsificationCurve& c2 = summary.statistics[1][0].sparsification;
  for (std::size_t k = 0; k < c1.fraction_removed.size() && k < c2.fraction_removed.size(); ++k) {
    curves << c1.fraction_removed[k] << ',' << c1.predicted[k] << ',' << c1.oracle[k] << ',' << c2.predicted[k] << ','
           << c2.oracle[k] << '\n';
  }
  WriteFileAtomically(directory + "/sparsification.csv", curves.str());
  std::ostringstream gp;
  gp << "# Re-plot with: gnuplot sparsification.gp (reads sparsification.csv)\n"
     << "set datafile separator ','\nset key top right\nset grid\n"
     << "set title 'Sparsification: mean true error (MAE) of the rows left, removing the highest Phi_c first'\n"
     << "set xlabel 'fraction of (pose, texture) rows removed'\nset ylabel 'mean MAE left / mean MAE of all'\n";
  const std::string sparsification_plot =
      "plot 'sparsification.csv' every ::1 using 1:2 with lines lw 2 title 'by Phi, Eq. 1 (ulr)', "
      "'' every ::1 using 1:4 with lines lw 2 title 'by Phi, Eq. 2 (proposed)', "
      "'' every ::1 using 1:3 with lines lw 2 dt 2 title 'oracle (by true error)'";
  gp << Terminals("sparsification", sparsification_plot);
  RunGnuplot(directory, "sparsification", gp.str());

  // Φ_c against E_c, one chart per metric (columns of truth.csv: 8/9 Φ, 10 MAE, 16 used).
  for (int m = 0; m < 2; ++m) {
    const std::string name = std::string("phi_vs_error_") + metric_keys[m];
    std::ostringstream scatter;
    scatter << "# Re-plot with: gnuplot " << name << ".gp (reads truth.csv)\n"
            << "set datafile separator ','\nset key top left\nset grid\n"
            << "set title 'Phi_c (" << metric_names[m] << ") against the true error of the view rendered with c'\n"
            << "set xlabel 'Phi_c'\nset ylabel 'true error E_c (MAE, linear RGB)'\n";
    const int column = m == 0 ? 8 : 9;
    const std::string plot = "plot 'truth.csv' every ::1 using ($16 == 1 ? $" + std::to_string(column) +
                             " : 1/0):10 with points pt 7 ps 0.3 title 'every texture', "
                             "'' every ::1 using ($" + std::to_string(m == 0 ? 13 : 14) + " == 1 && $16 == 1 ? $" +
                             std::to_string(column) + " : 1/0):10 with points pt 7 ps 0.8 title 'argmin Phi_c'";
    scatter << Terminals(name, plot);
    RunGnuplot(directory, name, scatter.str());
  }

  // E(t) beside Φ(t) for a trajectory.
  const bool timed = !rows.empty() && rows.front().timed;
  if (timed) {
    std::ostringstream et;
    et.precision(9);
    et << "t,error_argmin_eq2,error_nearest,phi_argmin_eq2,phi_nearest_eq2\n";
    for (std::size_t first = 0; first < rows.size();) {
      std::size_t end = first;
      while (end < rows.size() && rows[end].view == rows[first].view) ++end;
      const TruthRow *argmin = nullptr, *nearest = nullptr;
      for (std::size_t r = first; r < end; ++r) {
        if (rows[r].argmin_eq2) argmin = &rows[r];
        if (rows[r].nearest) nearest = &rows[r];
      }
      if (argmin && nearest) {
        et << rows[first].t_s << ',' << argmin->error.mean_absolute_error << ',' << nearest->error.mean_absolute_error
           << ',' << argmin->phi_eq2 << ',' << nearest->phi_eq2 << '\n';
      }
      first = end;
    }
    WriteFileAtomically(directory + "/error_t.csv", et.str());
    std::ostringstream gp_t;
    gp_t << "# Re-plot with: gnuplot error_t.gp (reads error_t.csv)\n"
         << "set datafile separator ','\nset key top right box opaque\nset grid\n"
         << "set title 'True error E(t) and Phi(t) along the trajectory'\nset xlabel 't (s)'\n"
         << "set ylabel 'true error (MAE, linear RGB)'\nset y2label 'Phi_c (Eq. 2)'\nset y2tics\nset ytics nomirror\n";
    const std::string plot =
        "plot 'error_t.csv' every ::1 using 1:2 with lines lw 2 title 'E, argmin texture', "
        "'' every ::1 using 1:3 with lines lw 2 title 'E, nearest camera', "
        "'' every ::1 using 1:4 axes x1y2 with lines lw 1 dt 2 title 'Phi, argmin', "
        "'' every ::1 using 1:5 axes x1y2 with lines lw 1 dt 2 title 'Phi, nearest'";
    gp_t << Terminals("error_t", plot);
    RunGnuplot(directory, "error_t", gp_t.str());
  }
}

}  // namespace gf
