#include "guidefield/study/gradient_study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>

#include <tbb/parallel_for.h>

#include "guidefield/core/error.h"
#include "guidefield/core/units.h"
#include "guidefield/sources/analytic_field.h"
#include "guidefield/sources/cache.h"
#include "guidefield/sources/direct_field.h"
#include "guidefield/sources/finite_difference.h"
#include "guidefield/sources/global_surrogate.h"
#include "guidefield/sources/grid.h"
#include "guidefield/sources/local_surrogate.h"
#include "guidefield/sources/sampling.h"
#include "guidefield/store/fingerprint.h"
#include "guidefield/store/gradient_method.h"
#include "guidefield/viz/chart.h"
#include "internal/statistics.h"
#include "internal/files.h"
#include "internal/progress_reporter.h"
#include "internal/stringprintf.h"

namespace gf {
namespace {

using Clock = std::chrono::steady_clock;
double MicrosecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
}

// What one method with one setting needs alive while it answers: the
// objects are built by `make` (its time is the method's build time).
struct Stack {
  std::vector<std::shared_ptr<void>> keep_alive;
  const FieldSource* source = nullptr;
  std::size_t model_values = 0, model_bytes = 0;  // a fitted model's size
  double model_holdout_rms = 0.0, model_holdout_gradient_error = 0.0;
  template <typename T>
  T* Own(std::shared_ptr<T> object) {
    keep_alive.push_back(object);
    return object.get();
  }
};

// A cache over `field` kept alive by `stack`: of values (over a DirectField:
// the cached finite-difference methods) or of values and exact gradients
// (over an AnalyticField: cached-analytic, and what the surrogates fit).
CachedField* OwnCache(Stack& stack, const FieldEvaluator& field, std::uint64_t fingerprint, bool gradients,
                      double tolerance_m = CacheOptions{}.tolerance_m) {
  const FieldSource* base = gradients ? static_cast<const FieldSource*>(stack.Own(std::make_shared<AnalyticField>(field)))
                                      : stack.Own(std::make_shared<DirectField>(field));
  CacheOptions options;
  options.tolerance_m = tolerance_m;
  options.store_gradients = gradients;
  return stack.Own(std::make_shared<CachedField>(*base, fingerprint, options));
}

struct Method {
  std::string name, parameters;
  std::function<Stack()> make;
  int warm_repeats = 3;
};

std::vector<Method> MakeMethods(const FieldEvaluator& field, const ReferenceSet& reference, const StudyOptions& options,
                                std::vector<std::shared_ptr<FieldEvaluator>>* evaluators) {
  const Scene& scene = field.GetScene();
  auto at_width = [&](int width) {
    FieldOptions o = field.Options();
    o.view.width = width;
    o.view.height = width * 3 / 4;
    o.threads = 1;
    std::shared_ptr<FieldEvaluator> e(field.WithOptions(o).release());
    evaluators->push_back(e);
    return e;
  };
  const auto e80 = at_width(80), e160 = at_width(160), e320 = at_width(320);
  const std::uint64_t fingerprint160 = FieldFingerprint(scene, e160->Options());
  std::vector<Method> methods;
  auto fd = [&](std::shared_ptr<FieldEvaluator> e, FdScheme scheme, double step_m, double step_deg, int levels) {
    return [e, scheme, step_m, step_deg, levels] {
      Stack s;
      auto* direct = s.Own(std::make_shared<DirectField>(*e));
      FdOptions o;
      o.scheme = scheme;
      o.step_m = step_m;
      o.step_deg = step_deg;
      o.ridders_levels = levels;
      s.source = s.Own(std::make_shared<FiniteDifference>(*direct, o));
      return s;
    };
  };
  const std::vector<double> steps = options.quick ? std::vector<double>{0.02} : std::vector<double>{0.005, 0.02, 0.05};
  const std::vector<std::shared_ptr<FieldEvaluator>> resolutions =
      options.quick ? std::vector<std::shared_ptr<FieldEvaluator>>{e80} : std::vector<std::shared_ptr<FieldEvaluator>>{e80, e160, e320};
  for (const auto& e : resolutions) {
    for (double h : steps) {
      methods.push_back({GradientMethodName(GradientMethod::kDirectFd),
                         StringPrintf("central %dx%d h=%.3gm/%.3gdeg", e->Options().view.width,
                                      e->Options().view.height, h, h * kPoseMetricDegreesPerMetre),
                         fd(e, FdScheme::kCentral, h, h * kPoseMetricDegreesPerMetre, 2), 2});
    }
  }
  for (double h : steps) {
    // A study-only variant of direct-fd: forward differences, to chart what
    // the central scheme buys.
    methods.push_back({"forward-fd", StringPrintf("160x120 h=%.3gm/%.3gdeg", h, h * kPoseMetricDegreesPerMetre),
                       fd(e160, FdScheme::kForward, h, h * kPoseMetricDegreesPerMetre, 2), 2});
  }
  for (double h : options.quick ? std::vector<double>{0.05} : std::vector<double>{0.05, 0.1}) {
    methods.push_back({GradientMethodName(GradientMethod::kRidders),
                       StringPrintf("160x120 h0=%.3gm/%.3gdeg levels=5", h, h * kPoseMetricDegreesPerMetre),
                       fd(e160, FdScheme::kRidders, h, h * kPoseMetricDegreesPerMetre, 5), 1});
  }
  for (double tolerance : options.quick ? std::vector<double>{0.005} : std::vector<double>{0.001, 0.005, 0.02}) {
    methods.push_back({GradientMethodName(GradientMethod::kCachedFd),
                       StringPrintf("160x120 h=0.02m/2deg tol=%.3gm", tolerance),
                       [e160, tolerance, fingerprint160] {
                         Stack s;
                         s.source = OwnCache(s, *e160, fingerprint160, false, tolerance);
                         return s;
                       },
                       20});
  }
  // The exact gradient from the same cast, direct at three resolutions and
  // through a cache that keeps it.
  for (const auto& e : resolutions) {
    methods.push_back({GradientMethodName(GradientMethod::kAnalytic),
                       StringPrintf("%dx%d", e->Options().view.width, e->Options().view.height),
                       [e] {
                         Stack s;
                         s.source = s.Own(std::make_shared<AnalyticField>(*e));
                         return s;
                       },
                       3});
  }
  methods.push_back({GradientMethodName(GradientMethod::kCachedAnalytic), "160x120 tol=0.005m",
                     [e160, fingerprint160] {
                       Stack s;
                       s.source = OwnCache(s, *e160, fingerprint160, true);
                       return s;
                     },
                     20});
  const Bounds bounds = scene.Settings().bounds;
  const ProgressCallback progress = options.progress;
  if (!options.quick) {
    methods.push_back({GradientMethodName(GradientMethod::kGrid), "paper 40x40x36 at 0.15m/10deg 160x120",
                       [e160, bounds, fingerprint160, progress] {
                         Stack s;
                         auto* direct = s.Own(std::make_shared<DirectField>(*e160));
                         GridOptions go;
                         go.progress = progress;
                         s.source = s.Own(std::make_shared<SampledGrid>(*direct, bounds, go, fingerprint160));
                         s.model_values = 40 * 40 * 36;
                         s.model_bytes = s.model_values * sizeof(double);
                         return s;
                       },
                       200});
  }
  const std::vector<std::size_t> ks = options.quick ? std::vector<std::size_t>{20} : std::vector<std::size_t>{12, 20, 40};
  const std::vector<double> radii = options.quick ? std::vector<double>{0.06} : std::vector<double>{0.03, 0.06, 0.12};
  // Surrogate L over a cache of values only (fd: its gradient from the
  // quadratic fitted to values) or of values and exact gradients.
  auto local = [e160, fingerprint160](std::size_t k, double radius, RobustLoss loss, bool gradients = false) {
    return [e160, fingerprint160, k, radius, loss, gradients] {
      Stack s;
      const CachedField* cache = OwnCache(s, *e160, fingerprint160, gradients);
      LocalSurrogateOptions lo;
      lo.neighbours = k;
      lo.radius_m = radius;
      lo.loss = loss;
      s.source = s.Own(std::make_shared<LocalSurrogate>(*cache, lo));
      return s;
    };
  };
  for (std::size_t k : ks) {
    for (double r : radii) {
      methods.push_back({GradientMethodName(GradientMethod::kLocal), StringPrintf("huber k=%zu r=%.3gm", k, r),
                         local(k, r, RobustLoss::kHuber), 20});
    }
  }
  methods.push_back({GradientMethodName(GradientMethod::kLocal), "no robust loss k=20 r=0.06m", local(20, 0.06, RobustLoss::kNone), 20});
  for (double r : radii) {
    methods.push_back({GradientMethodName(GradientMethod::kLocal), StringPrintf("with gradients huber k=20 r=%.3gm", r),
                       local(20, r, RobustLoss::kHuber, true), 20});
  }
  // The global surrogate: the adaptive default, and each number of levels
  // from the default coarse grid (1: the coarse level alone).
  const int sample_count = options.quick ? 3000 : options.global_samples;
  const std::uint64_t seed = options.seed;
  // Samples with exact gradients; the values-only fit drops the gradients.
  // None within kHeldOutRadiusM of a reference pose: the reference's open
  // poses are drawn like these (RandomWalkablePoses with the same seed would
  // give the very same poses), and a surrogate must be judged where it was
  // not fitted.
  constexpr double kHeldOutRadiusM = 0.1;
  std::vector<Pose> reference_poses;
  for (const ReferencePose& r : reference.poses) reference_poses.push_back(r.pose);
  auto samples = std::make_shared<std::vector<CachedSample>>();
  auto global = [=](int max_levels, double tolerance, bool gradients) {
    return [=] {
      Stack s;
      if (samples->empty()) {
        std::vector<Pose> poses;
        for (const Pose& pose : RandomWalkablePoses(e160->GetScene(), e160->GetRaycaster(), sample_count, seed)) {
          const bool near_reference = std::any_of(reference_poses.begin(), reference_poses.end(), [&](const Pose& r) {
            return EmbeddedDistance(pose, r) < kHeldOutRadiusM;
          });
          if (!near_reference) poses.push_back(pose);
        }
        Stack sampling;
        *samples = SampleFieldWithGradients(*OwnCache(sampling, *e160, fingerprint160, true), poses,
                                            "global surrogate samples", progress);
      }
      std::vector<CachedSample> values_only;
      if (!gradients) {
        for (const CachedSample& sample : *samples) values_only.emplace_back(sample.pose, sample.phi);
      }
      GlobalSurrogateOptions go;
      go.max_levels = max_levels;
      go.tolerance = tolerance;
      go.seed = seed;
      GlobalFitReport report;
      s.source = s.Own(std::make_shared<GlobalSurrogate>(
          GlobalSurrogate::Fit(gradients ? *samples : values_only, bounds, go, fingerprint160, &report)));
      s.model_values = report.control_values;
      s.model_bytes = report.bytes;
      s.model_holdout_rms = report.holdout_rms;
      s.model_holdout_gradient_error = report.holdout_gradient_error;
      return s;
    };
  };
  const GlobalSurrogateOptions defaults;
  methods.push_back({GradientMethodName(GradientMethod::kGlobal),
                     StringPrintf("adaptive values+gradients tol=%.3g", defaults.tolerance),
                     global(defaults.max_levels, defaults.tolerance, true), 200});
  methods.push_back({GradientMethodName(GradientMethod::kGlobal),
                     StringPrintf("adaptive values only tol=%.3g", defaults.tolerance),
                     global(defaults.max_levels, defaults.tolerance, false), 200});
  for (int levels = 1; levels <= (options.quick ? 1 : defaults.max_levels); ++levels) {
    methods.push_back({GradientMethodName(GradientMethod::kGlobal),
                       StringPrintf("values+gradients levels<=%d from %.3gm/%.3gdeg tol=0", levels,
                                    defaults.coarse.spacing_m, defaults.coarse.spacing_deg),
                       global(levels, 0.0, true), 200});
  }
  return methods;
}

}  // namespace

void CompareGradients(const PoseGradient& g, const PoseGradient& reference, double* relative_error, double* angle_deg) {
  const double norm_ref = PoseMetricNorm(reference), norm_g = PoseMetricNorm(g);
  *relative_error = RelativeGradientError(g, reference);
  if (norm_ref == 0.0 || norm_g == 0.0) {
    *angle_deg = (norm_ref == 0.0 && norm_g == 0.0) ? 0.0 : 90.0;
    return;
  }
  const double s = kPoseMetricDegreesPerMetre * kPoseMetricDegreesPerMetre;
  const double cosine = (g.d_dx * reference.d_dx + g.d_dy * reference.d_dy + s * g.d_dtheta * reference.d_dtheta) /
                        (norm_g * norm_ref);
  *angle_deg = std::acos(std::clamp(cosine, -1.0, 1.0)) * 180.0 / kPi;
}

std::vector<StudyRow> RunGradientStudy(const FieldEvaluator& field, const ReferenceSet& reference,
                                       const StudyOptions& options, std::vector<StudyMeasurement>* detail,
                                       std::vector<std::string>* skipped) {
  std::vector<std::shared_ptr<FieldEvaluator>> evaluators;
  const std::vector<Method> methods = MakeMethods(field, reference, options, &evaluators);
  std::vector<StudyRow> rows;
  ProgressReporter progress(options.progress, "gradient methods", methods.size());
  for (const Method& method : methods) {
    const auto build_start = Clock::now();
    Stack stack;
    try {
      stack = method.make();
    } catch (const InputError& e) {
      // A setting the data cannot support (e.g. more spline control points
      // than samples): reported, not fatal.
      if (skipped) skipped->push_back(method.name + " (" + method.parameters + "): " + e.what());
      progress.Advance();
      continue;
    }
    const double build_us = MicrosecondsSince(build_start);
    std::vector<double> cold, warm, open_errors, open_angles, open_value_errors, hard_errors, evaluations;
    std::size_t low = 0;
    for (std::size_t n = 0; n < reference.poses.size(); ++n) {
      const ReferencePose& r = reference.poses[n];
      StudyMeasurement m;
      m.method = method.name;
      m.parameters = method.parameters;
      m.pose_index = n;
      m.kind = r.kind;
      auto t = Clock::now();
      const FieldGradient first = stack.source->Gradient(r.pose);
      m.cold_us = MicrosecondsSince(t) + (n == 0 ? build_us : 0.0);
      t = Clock::now();
      FieldGradient again;
      for (int k = 0; k < method.warm_repeats; ++k) again = stack.source->Gradient(r.pose);
      m.warm_us = MicrosecondsSince(t) / method.warm_repeats;
      m.evaluations = static_cast<double>(first.cost.evaluations);
      m.value_error = std::fabs(first.phi - r.phi);
      // Against the reference per component: central, or at a kink the
      // one-sided slope nearer to the answer (reference.h).
      double unused = 0.0;
      CompareGradients(first.gradient, ReferenceGradientFor(r, first.gradient), &unused, &m.gradient_angle_deg);
      m.gradient_rel_error = ReferenceError(r, first.gradient);
      m.finite = std::isfinite(first.phi) && std::isfinite(first.gradient.d_dx) &&
                 std::isfinite(first.gradient.d_dy) && std::isfinite(first.gradient.d_dtheta);
      m.confidence = ConfidenceName(first.confidence);
      if (first.confidence != Confidence::kExact && first.confidence != Confidence::kHigh) ++low;
      cold.push_back(m.cold_us - (n == 0 ? build_us : 0.0));
      warm.push_back(m.warm_us);
      evaluations.push_back(m.evaluations);
      if (IsHard(r.kind)) {
        hard_errors.push_back(m.gradient_rel_error);
      } else {
        open_errors.push_back(m.gradient_rel_error);
        open_angles.push_back(m.gradient_angle_deg);
        open_value_errors.push_back(m.value_error);
      }
      if (detail) detail->push_back(m);
    }
    StudyRow row;
    row.method = method.name;
    row.parameters = method.parameters;
    row.cold_us = stats::Median(cold, 0.0);
    row.warm_us = stats::Median(warm, 0.0);
    double sum = 0.0;
    for (double e : evaluations) sum += e;
    row.evaluations = evaluations.empty() ? 0.0 : sum / evaluations.size();
    row.value_error = stats::Median(open_value_errors, 0.0);
    row.gradient_rel_error = stats::Median(open_errors, 0.0);
    row.gradient_rel_error_p90 = stats::Percentile(open_errors, 0.9, 0.0);
    row.gradient_angle_deg = stats::Median(open_angles, 0.0);
    row.hard_gradient_rel_error = stats::Median(hard_errors, 0.0);
    row.low_confidence_share = reference.poses.empty() ? 0.0 : static_cast<double>(low) / reference.poses.size();
    row.build_s = build_us * 1e-6;
    row.model_values = stack.model_values;
    row.model_bytes = stack.model_bytes;
    row.model_holdout_rms = stack.model_holdout_rms;
    row.model_holdout_gradient_error = stack.model_holdout_gradient_error;
    rows.push_back(row);
    progress.Advance();
  }
  progress.Finish();
  MarkPareto(&rows);
  return rows;
}

void MarkPareto(std::vector<StudyRow>* rows) {
  for (StudyRow& a : *rows) {
    a.pareto = true;
    for (const StudyRow& b : *rows) {
      const bool no_worse = b.warm_us <= a.warm_us && b.gradient_rel_error <= a.gradient_rel_error;
      const bool better = b.warm_us < a.warm_us || b.gradient_rel_error < a.gradient_rel_error;
      if (&a != &b && no_worse && better) {
        a.pareto = false;
        break;
      }
    }
  }
}

void WriteStudy(const std::string& directory, const std::vector<StudyRow>& rows,
                const std::vector<StudyMeasurement>& detail) {
  auto write = [&](const std::string& name, const std::string& text) { WriteFileAtomically(directory + "/" + name, text); };
  std::ostringstream csv;
  csv.precision(6);
  csv << "method,parameters,build_s,cold_us,warm_us,evaluations,value_error,gradient_rel_error,"
         "gradient_rel_error_p90,gradient_angle_deg,hard_gradient_rel_error,low_confidence_share,pareto,"
         "model_values,model_bytes,model_holdout_rms,model_holdout_gradient_error\n";
  for (const StudyRow& r : rows) {
    csv << r.method << ",\"" << r.parameters << "\"," << r.build_s << ',' << r.cold_us << ',' << r.warm_us << ','
        << r.evaluations << ',' << r.value_error << ',' << r.gradient_rel_error << ',' << r.gradient_rel_error_p90
        << ',' << r.gradient_angle_deg << ',' << r.hard_gradient_rel_error << ',' << r.low_confidence_share << ','
        << (r.pareto ? 1 : 0) << ',' << r.model_values << ',' << r.model_bytes << ',' << r.model_holdout_rms << ','
        << r.model_holdout_gradient_error << '\n';
  }
  write("gradients.csv", csv.str());
  std::ostringstream detail_csv;
  detail_csv.precision(6);
  detail_csv << "method,parameters,pose,kind,cold_us,warm_us,evaluations,value_error,gradient_rel_error,"
                "gradient_angle_deg,finite,confidence\n";
  for (const StudyMeasurement& m : detail) {
    detail_csv << m.method << ",\"" << m.parameters << "\"," << m.pose_index << ',' << PoseKindName(m.kind) << ','
               << m.cold_us << ',' << m.warm_us << ',' << m.evaluations << ',' << m.value_error << ','
               << m.gradient_rel_error << ',' << m.gradient_angle_deg << ',' << (m.finite ? 1 : 0) << ','
               << m.confidence << '\n';
  }
  write("gradients_detail.csv", detail_csv.str());
  // Four panels: warm and cold time against the median error on open and
  // on hard poses, one series per method; the Pareto front (warm, open) as a
  // line through its rows. The parameters column holds no commas.
  std::ostringstream gp;
  gp << "# Re-plot with: gnuplot gradients.gp (reads gradients.csv)\n"
        "set datafile separator ','\n"
        "set logscale xy\n"
        "set key outside right top\n"
        "set grid\n"
        "methods = 'direct-fd forward-fd ridders cached-fd grid local global analytic cached-analytic'\n";
  auto panel = [](int time_column, int error_column, const char* xlabel, const char* ylabel, bool front) {
    std::ostringstream p;
    p << "set xlabel '" << xlabel << "'\nset ylabel '" << ylabel << "'\n"
      << "plot for [m in methods] 'gradients.csv' using ($" << time_column << " > 0 ? $" << time_column
      << " : 1/0):(strcol(1) eq m && $" << error_column << " > 0 ? $" << error_column
      << " : 1/0) with points pointsize 1.3 title m";
    if (front) {
      p << ", \\\n     '< (head -n 1 gradients.csv; tail -n +2 gradients.csv | awk -F, \"\\$13==1\" | sort -t, -k5 -g)' "
           "using 5:8 with linespoints lw 2 lc rgb 'black' pt 6 ps 2 title 'Pareto front'";
    }
    p << "\n";
    return p.str();
  };
  const std::string body = "set multiplot layout 2,2 title 'Gradients of Phi: speed against accuracy'\n" +
                           panel(5, 8, "warm time per gradient (us)", "median rel. error, open poses", true) +
                           panel(4, 8, "cold time per gradient (us)", "median rel. error, open poses", false) +
                           panel(5, 11, "warm time per gradient (us)", "median rel. error, hard poses", false) +
                           panel(4, 11, "cold time per gradient (us)", "median rel. error, hard poses", false) +
                           "unset multiplot\n";
  gp << "set terminal svg size 1500,1000 dynamic font 'Helvetica,12'\nset output 'gradients.svg'\n" << body
     << "set terminal pngcairo size 1500,1000 font 'Helvetica,11'\nset output 'gradients.png'\n" << body;
  RunGnuplot(directory, "gradients", gp.str());
}

}  // namespace gf
