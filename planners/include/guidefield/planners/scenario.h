// guidefield — what the virtual user wants to do: the user's own input
// velocity over time (Sect. 4.2 of the paper, and more).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "guidefield/core/pose.h"
#include "guidefield/core/velocity.h"

namespace gf {

class Scenario {
 public:
  virtual ~Scenario() = default;
  virtual std::string Name() const = 0;
  virtual Pose Start() const = 0;
  virtual double DurationS() const = 0;
  // The user's input at time t (seconds from the start) and pose; a
  // scripted input ignores the pose, a waypoint follower steers from it.
  virtual Velocity Input(double t_s, const Pose& pose) const = 0;
};

// The paper's two start poses (Sect. 4.2), in the bathhouse's frame.
inline constexpr Pose kScene1Start{3.7, 4.2, 225.0};
inline constexpr Pose kScene2Start{2.9, 0.5, 90.0};

// The paper's Scene 1: from kScene1Start, straight ahead at 0.83 m/s with no
// rotation, for 4 s.
std::unique_ptr<Scenario> MakeScene1Scenario();
// The paper's Scene 2: from kScene2Start, rotating clockwise at 40 °/s
// (omega = −40) with no translation, for 4 s.
std::unique_ptr<Scenario> MakeScene2Scenario();

// Scripted input from a CSV file with a header naming at least the columns
// t,vx,vy,omega (seconds; metres per second in the world frame; degrees per
// second), in any order; each row holds until the next. The start pose is
// given separately. Throws InputError "FILE:LINE: ..." for a missing column,
// a non-numeric or non-finite value, time going backwards, or no rows.
// The duration is the last row's t (plus `hold_last_s`).
// Details: names are trimmed of spaces, other columns are ignored; blank
// lines and lines starting with '#' are skipped; rows with equal t: the
// later wins; the first t must be ≥ 0; before it the input is zero. The
// name is the file's stem; a missing file is "FILE: cannot open".
std::unique_ptr<Scenario> LoadScriptedScenario(const std::string& path, const Pose& start,
                                               double hold_last_s = 0.0);

// Walks through waypoints (x, y in metres) at `speed_mps`, turning toward
// the next waypoint at up to `turn_rate_dps`; ends at the last one.
// Start(): the first waypoint, facing the second. The walker moves along its
// own heading: full speed within 30° of the target, speed·cos(error) beyond
// (never backwards), slowing within 0.083 m so as not to overshoot; a
// waypoint is reached within 0.05 m; after the last one the input is zero.
// DurationS() = path length / speed + total turning / turn rate + 1 s.
// Input is a pure function of (t, pose), so one scenario may serve many runs
// at once: the waypoint aimed at is the one the unhindered walker aims at at
// time t, or a later one if the pose has already reached it (or is nearer
// the next leg). Throws InputError for no waypoints, a non-finite one, or a
// speed or turn rate that is not finite and > 0.
std::unique_ptr<Scenario> MakeWaypointScenario(const std::vector<Pose>& waypoints, double speed_mps = 0.83,
                                               double turn_rate_dps = 90.0);

// A seeded random walk: speed and turn rate change at random every
// `segment_s` (speeds in [0, max_speed_mps], turn rates in
// [−max_turn_dps, max_turn_dps]), starting from `start`. Deterministic for a
// seed on every platform (gf::SeededRandom). The speed is along the heading
// of the pose passed to Input; after duration_s the last segment holds.
std::unique_ptr<Scenario> MakeRandomWalk(const Pose& start, std::uint64_t seed, double duration_s = 4.0,
                                         double max_speed_mps = 1.0, double max_turn_dps = 45.0,
                                         double segment_s = 0.5);

}  // namespace gf
