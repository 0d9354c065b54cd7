#include "guidefield/planners/scenario.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "guidefield/core/error.h"
#include "guidefield/core/random.h"
#include "guidefield/core/units.h"
#include "internal/files.h"
#include "internal/number.h"
#include "internal/stringprintf.h"

namespace gf {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Degrees(double radians) { return radians * (180.0 / kPi); }

bool FinitePose(const Pose& pose) {
  return std::isfinite(pose.x_m) && std::isfinite(pose.y_m) && std::isfinite(pose.theta_deg);
}

// ---------------------------------------------------------------------------
// A constant input (the paper's scenes).

class ConstantScenario final : public Scenario {
 public:
  ConstantScenario(std::string name, Pose start, double duration_s, Velocity input)
      : name_(std::move(name)), start_(start), duration_s_(duration_s), input_(input) {}
  std::string Name() const override { return name_; }
  Pose Start() const override { return start_; }
  double DurationS() const override { return duration_s_; }
  Velocity Input(double, const Pose&) const override { return input_; }

 private:
  std::string name_;
  Pose start_;
  double duration_s_;
  Velocity input_;
};

// ---------------------------------------------------------------------------
// Scripted input from a CSV file.

class ScriptedScenario final : public Scenario {
 public:
  ScriptedScenario(std::string name, Pose start, double duration_s, std::vector<double> times,
                   std::vector<Velocity> inputs)
      : name_(std::move(name)),
        start_(start),
        duration_s_(duration_s),
        times_(std::move(times)),
        inputs_(std::move(inputs)) {}
  std::string Name() const override { return name_; }
  Pose Start() const override { return start_; }
  double DurationS() const override { return duration_s_; }
  Velocity Input(double t_s, const Pose&) const override {
    if (!(t_s >= times_.front())) return {};  // before the first row (or NaN): standing still
    // times_ is strictly increasing: the row with the largest t_row ≤ t.
    const auto after = std::upper_bound(times_.begin(), times_.end(), t_s);
    return inputs_[static_cast<std::size_t>(after - times_.begin()) - 1];
  }

 private:
  std::string name_;
  Pose start_;
  double duration_s_;
  std::vector<double> times_;     // strictly increasing
  std::vector<Velocity> inputs_;  // inputs_[i] holds from times_[i]
};

// The fields of a CSV line, each without the white space around it.
std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = line.find(',', begin);
    const std::size_t length = comma == std::string::npos ? std::string::npos : comma - begin;
    fields.emplace_back(TrimBlanks(std::string_view(line).substr(begin, length)));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return fields;
}

// ---------------------------------------------------------------------------
// The waypoint follower.

constexpr double kReachedM = 0.05;      // a waypoint counts as reached this close
constexpr double kFullSpeedDeg = 30.0;  // full speed once the heading error is this small
constexpr double kTurnTauS = 0.1;       // below turn_rate · kTurnTauS of error, omega = error / kTurnTauS
constexpr double kArriveTauS = 0.1;     // speed ≤ distance / kArriveTauS: no overshooting a waypoint
constexpr double kScheduleDtS = 1.0 / 240.0;

double DistanceToSegment(double px, double py, const Pose& a, const Pose& b) {
  const double ex = b.x_m - a.x_m, ey = b.y_m - a.y_m;
  const double length2 = ex * ex + ey * ey;
  double s = 0.0;
  if (length2 > 0.0) s = std::clamp(((px - a.x_m) * ex + (py - a.y_m) * ey) / length2, 0.0, 1.0);
  return std::hypot(px - (a.x_m + s * ex), py - (a.y_m + s * ey));
}

class WaypointScenario final : public Scenario {
 public:
  WaypointScenario(std::vector<Pose> waypoints, double speed_mps, double turn_rate_dps)
      : waypoints_(std::move(waypoints)), speed_mps_(speed_mps), turn_rate_dps_(turn_rate_dps) {
    // The heading toward the first waypoint that differs from the first one.
    start_ = waypoints_.front();
    double heading = start_.theta_deg;
    bool have_heading = false;
    double path_m = 0.0, turning_deg = 0.0;
    for (std::size_t i = 1; i < waypoints_.size(); ++i) {
      const double dx = waypoints_[i].x_m - waypoints_[i - 1].x_m;
      const double dy = waypoints_[i].y_m - waypoints_[i - 1].y_m;
      const double length = std::hypot(dx, dy);
      if (length <= 0.0) continue;
      path_m += length;
      const double direction = Degrees(std::atan2(dy, dx));
      if (have_heading) turning_deg += std::abs(AngleDifferenceDegrees(direction, heading));
      if (!have_heading) start_.theta_deg = direction;
      heading = direction;
      have_heading = true;
    }
    start_.theta_deg = WrapDegrees(start_.theta_deg);
    duration_s_ = path_m / speed_mps_ + turning_deg / turn_rate_dps_ + 1.0;
    BuildSchedule();
  }

  std::string Name() const override { return "waypoints"; }
  Pose Start() const override { return start_; }
  double DurationS() const override { return duration_s_; }

  Velocity Input(double t_s, const Pose& pose) const override {
    return Steer(Advance(ScheduledTarget(t_s), pose), pose);
  }

 private:
  // The waypoint the unhindered follower heads for at time t (never "done":
  // only reaching the last waypoint ends the walk).
  std::size_t ScheduledTarget(double t_s) const {
    if (waypoints_.size() < 2) return waypoints_.size();
    const auto passed = std::upper_bound(reached_s_.begin(), reached_s_.end(), t_s) - reached_s_.begin();
    return std::min<std::size_t>(1 + static_cast<std::size_t>(passed), waypoints_.size() - 1);
  }

  // Moves on from target k while the pose has reached it (within 0.05 m) or
  // is already nearer the next leg than the current one. k == size() is done.
  std::size_t Advance(std::size_t k, const Pose& pose) const {
    const std::size_t n = waypoints_.size();
    while (k < n) {
      const Pose& target = waypoints_[k];
      if (std::hypot(pose.x_m - target.x_m, pose.y_m - target.y_m) < kReachedM) {
        ++k;
        continue;
      }
      if (k + 1 < n && DistanceToSegment(pose.x_m, pose.y_m, target, waypoints_[k + 1]) <
                           DistanceToSegment(pose.x_m, pose.y_m, waypoints_[k - 1], target) - 1e-9) {
        ++k;
        continue;
      }
      break;
    }
    return k;
  }

  Velocity Steer(std::size_t k, const Pose& pose) const {
    if (k >= waypoints_.size()) return {};
    const double dx = waypoints_[k].x_m - pose.x_m, dy = waypoints_[k].y_m - pose.y_m;
    const double distance = std::hypot(dx, dy);
    if (!(distance > 0.0)) return {};
    const double error = AngleDifferenceDegrees(Degrees(std::atan2(dy, dx)), pose.theta_deg);
    Velocity v;
    v.omega_dps = std::clamp(error / kTurnTauS, -turn_rate_dps_, turn_rate_dps_);
    double speed = std::abs(error) <= kFullSpeedDeg ? speed_mps_
                                                     : speed_mps_ * std::max(0.0, std::cos(DegreesToRadians(error)));
    speed = std::min(speed, distance / kArriveTauS);
    const double heading = DegreesToRadians(pose.theta_deg);
    v.vx_mps = speed * std::cos(heading);
    v.vy_mps = speed * std::sin(heading);
    return v;
  }

  // Walks the follower unhindered (Euler, 1/240 s) and notes when each
  // intermediate waypoint is reached; this makes Input a pure function of
  // (t, pose), safe to call from many threads and for many runs at once.
  void BuildSchedule() {
    const std::size_t n = waypoints_.size();
    if (n < 3) return;
    reached_s_.assign(n - 2, kInf);  // reached_s_[j] is when waypoint j + 1 was reached
    Pose pose = start_;
    std::size_t k = 1;
    const double limit_s = 10.0 * duration_s_ + 10.0;
    const auto steps = static_cast<long long>(std::ceil(limit_s / kScheduleDtS));
    for (long long step = 0; step <= steps && k < n - 1; ++step) {
      const double t = static_cast<double>(step) * kScheduleDtS;
      const std::size_t next = Advance(k, pose);
      for (std::size_t j = k; j < next && j < n - 1; ++j) reached_s_[j - 1] = t;
      k = next;
      if (k >= n - 1) break;
      const Velocity v = Steer(k, pose);
      pose.x_m += v.vx_mps * kScheduleDtS;
      pose.y_m += v.vy_mps * kScheduleDtS;
      pose.theta_deg = WrapDegrees(pose.theta_deg + v.omega_dps * kScheduleDtS);
    }
    // Non-decreasing by construction; unreached ones stay +inf.
  }

  std::vector<Pose> waypoints_;
  double speed_mps_;
  double turn_rate_dps_;
  Pose start_;
  double duration_s_ = 0.0;
  std::vector<double> reached_s_;
};

// ---------------------------------------------------------------------------
// The seeded random walk.

class RandomWalkScenario final : public Scenario {
 public:
  RandomWalkScenario(Pose start, std::uint64_t seed, double duration_s, double segment_s,
                     std::vector<std::pair<double, double>> segments)
      : start_(start), seed_(seed), duration_s_(duration_s), segment_s_(segment_s), segments_(std::move(segments)) {}
  std::string Name() const override { return "random_walk_" + std::to_string(seed_); }
  Pose Start() const override { return start_; }
  double DurationS() const override { return duration_s_; }
  Velocity Input(double t_s, const Pose& pose) const override {
    if (!(t_s >= 0.0)) return {};
    const double index = std::floor(t_s / segment_s_);
    const std::size_t i = index >= static_cast<double>(segments_.size())
                              ? segments_.size() - 1
                              : static_cast<std::size_t>(index);
    const double speed = segments_[i].first;
    const double heading = DegreesToRadians(pose.theta_deg);
    Velocity v;
    v.vx_mps = speed * std::cos(heading);
    v.vy_mps = speed * std::sin(heading);
    v.omega_dps = segments_[i].second;
    return v;
  }

 private:
  Pose start_;
  std::uint64_t seed_;
  double duration_s_;
  double segment_s_;
  std::vector<std::pair<double, double>> segments_;  // (speed m/s, omega °/s) per segment
};

}  // namespace

std::unique_ptr<Scenario> MakeScene1Scenario() {
  const double speed = 0.83, heading = kScene1Start.theta_deg;
  Velocity input;
  input.vx_mps = speed * std::cos(DegreesToRadians(heading));
  input.vy_mps = speed * std::sin(DegreesToRadians(heading));
  return std::make_unique<ConstantScenario>("scene1", kScene1Start, 4.0, input);
}

std::unique_ptr<Scenario> MakeScene2Scenario() {
  Velocity input;
  input.omega_dps = -40.0;
  return std::make_unique<ConstantScenario>("scene2", kScene2Start, 4.0, input);
}

std::unique_ptr<Scenario> LoadScriptedScenario(const std::string& path, const Pose& start, double hold_last_s) {
  if (!std::isfinite(hold_last_s) || hold_last_s < 0.0) {
    throw InputError(path + ": hold_last_s must be finite and >= 0, got " + StringPrintf("%g", hold_last_s));
  }
  if (!FinitePose(start)) throw InputError(path + ": the start pose must be finite");
  RequireRegularFile(path, "cannot open (missing file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");

  static const std::array<const char*, 4> kRequired{"t", "vx", "vy", "omega"};
  std::array<std::size_t, 4> column{};  // index of t, vx, vy, omega in a row
  std::size_t field_count = 0;
  bool have_header = false;
  std::vector<double> times;
  std::vector<Velocity> inputs;
  std::string line;
  long long line_number = 0;
  auto fail = [&](long long at, const std::string& what) {
    throw InputError(path + ":" + std::to_string(at) + ": " + what);
  };

  while (std::getline(in, line)) {
    ++line_number;
    if (line_number == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);  // UTF-8 BOM
    const std::string_view trimmed = TrimBlanks(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::vector<std::string> fields = SplitFields(line);

    if (!have_header) {
      field_count = fields.size();
      for (std::size_t c = 0; c < kRequired.size(); ++c) {
        std::size_t found = fields.size();
        for (std::size_t f = 0; f < fields.size(); ++f) {
          if (fields[f] != kRequired[c]) continue;
          if (found != fields.size()) fail(line_number, std::string("duplicate column \"") + kRequired[c] + "\"");
          found = f;
        }
        if (found == fields.size()) {
          fail(line_number, std::string("missing column \"") + kRequired[c] +
                                "\" (the header must name t,vx,vy,omega)");
        }
        column[c] = found;
      }
      have_header = true;
      continue;
    }

    if (fields.size() != field_count) {
      fail(line_number, "expected " + std::to_string(field_count) + " fields as in the header, got " +
                            std::to_string(fields.size()));
    }
    std::array<double, 4> values{};
    for (std::size_t c = 0; c < kRequired.size(); ++c) {
      const std::string& field = fields[column[c]];
      if (field.empty()) fail(line_number, std::string("column \"") + kRequired[c] + "\": empty value");
      // The one number grammar of text inputs (internal/number.h).
      const NumberStatus status = ParseDouble(field, &values[c]);
      if (status == NumberStatus::kNotFinite) {  // nan, inf, or out of range
        fail(line_number, std::string("column \"") + kRequired[c] + "\": \"" + field + "\" is not finite");
      }
      if (status != NumberStatus::kOk) {
        fail(line_number, std::string("column \"") + kRequired[c] + "\": \"" + field + "\" is not a number");
      }
    }
    Velocity input{values[1], values[2], values[3]};
    const double t = values[0];
    if (times.empty()) {
      if (t < 0.0) fail(line_number, StringPrintf("the first row's t is negative (%g)", t));
    } else if (t < times.back()) {
      fail(line_number, StringPrintf("t goes backwards (%g after %g)", t, times.back()));
    } else if (t == times.back()) {
      inputs.back() = input;  // the later row wins
      continue;
    }
    times.push_back(t);
    inputs.push_back(input);
  }
  if (in.bad()) throw InputError(path + ": read error");
  if (!have_header) fail(std::max(1LL, line_number), "no header row (expected columns t,vx,vy,omega)");
  if (times.empty()) fail(std::max(1LL, line_number), "no data rows after the header");

  const double duration = times.back() + hold_last_s;
  return std::make_unique<ScriptedScenario>(std::filesystem::path(path).stem().string(), start, duration,
                                            std::move(times), std::move(inputs));
}

std::unique_ptr<Scenario> MakeWaypointScenario(const std::vector<Pose>& waypoints, double speed_mps,
                                               double turn_rate_dps) {
  if (waypoints.empty()) throw InputError("waypoints: need at least one waypoint");
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (!FinitePose(waypoints[i])) throw InputError("waypoints: waypoint " + std::to_string(i) + " is not finite");
  }
  if (!std::isfinite(speed_mps) || speed_mps <= 0.0) {
    throw InputError("waypoints: speed must be finite and > 0, got " + StringPrintf("%g", speed_mps));
  }
  if (!std::isfinite(turn_rate_dps) || turn_rate_dps <= 0.0) {
    throw InputError("waypoints: turn rate must be finite and > 0, got " + StringPrintf("%g", turn_rate_dps));
  }
  return std::make_unique<WaypointScenario>(waypoints, speed_mps, turn_rate_dps);
}

std::unique_ptr<Scenario> MakeRandomWalk(const Pose& start, std::uint64_t seed, double duration_s,
                                         double max_speed_mps, double max_turn_dps, double segment_s) {
  if (!FinitePose(start)) throw InputError("random walk: the start pose must be finite");
  if (!std::isfinite(duration_s) || duration_s <= 0.0) {
    throw InputError("random walk: duration must be finite and > 0, got " + StringPrintf("%g", duration_s));
  }
  if (!std::isfinite(max_speed_mps) || max_speed_mps < 0.0) {
    throw InputError("random walk: max speed must be finite and >= 0, got " + StringPrintf("%g", max_speed_mps));
  }
  if (!std::isfinite(max_turn_dps) || max_turn_dps < 0.0) {
    throw InputError("random walk: max turn rate must be finite and >= 0, got " + StringPrintf("%g", max_turn_dps));
  }
  if (!std::isfinite(segment_s) || segment_s <= 0.0) {
    throw InputError("random walk: segment length must be finite and > 0, got " + StringPrintf("%g", segment_s));
  }
  const double count = std::ceil(duration_s / segment_s);
  if (count > 1e7) throw InputError("random walk: more than 10^7 segments (duration / segment too large)");
  const std::size_t segments = std::max<std::size_t>(1, static_cast<std::size_t>(count));
  SeededRandom random(seed);
  std::vector<std::pair<double, double>> drawn;
  drawn.reserve(segments);
  for (std::size_t i = 0; i < segments; ++i) {
    const double speed = random.Uniform(0.0, max_speed_mps);
    const double omega = random.Uniform(-max_turn_dps, max_turn_dps);
    drawn.emplace_back(speed, omega);
  }
  Pose wrapped = start;
  wrapped.theta_deg = WrapDegrees(start.theta_deg);
  return std::make_unique<RandomWalkScenario>(wrapped, seed, duration_s, segment_s, std::move(drawn));
}

}  // namespace gf
