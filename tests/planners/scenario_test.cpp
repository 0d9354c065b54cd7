#include "guidefield/planners/scenario.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "guidefield/core/error.h"
#include "test_util.h"

namespace gf {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The message of the InputError that `f` throws ("" if it throws none).
template <typename F>
std::string InputErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenes, Scene1WalksStraightAt225Degrees) {
  const auto scene = MakeScene1Scenario();
  EXPECT_EQ(scene->Name(), "scene1");
  EXPECT_DOUBLE_EQ(scene->Start().x_m, 3.7);
  EXPECT_DOUBLE_EQ(scene->Start().y_m, 4.2);
  EXPECT_DOUBLE_EQ(scene->Start().theta_deg, 225.0);
  EXPECT_DOUBLE_EQ(scene->DurationS(), 4.0);
  const double vx = 0.83 * std::cos(225.0 * kPi / 180.0), vy = 0.83 * std::sin(225.0 * kPi / 180.0);
  EXPECT_NEAR(vx, -0.83 / std::sqrt(2.0), 1e-12);
  for (double t : {0.0, 0.5, 1.0, 2.345, 3.99, 4.0}) {
    // The input does not depend on the pose either.
    const Velocity v = scene->Input(t, {1.0, 2.0, 17.0});
    EXPECT_NEAR(v.vx_mps, vx, 1e-12) << t;
    EXPECT_NEAR(v.vy_mps, vy, 1e-12) << t;
    EXPECT_EQ(v.omega_dps, 0.0) << t;
  }
}

TEST(Scenes, Scene2RotatesClockwiseAt40DegreesPerSecond) {
  const auto scene = MakeScene2Scenario();
  EXPECT_EQ(scene->Name(), "scene2");
  EXPECT_DOUBLE_EQ(scene->Start().x_m, 2.9);
  EXPECT_DOUBLE_EQ(scene->Start().y_m, 0.5);
  EXPECT_DOUBLE_EQ(scene->Start().theta_deg, 90.0);
  EXPECT_DOUBLE_EQ(scene->DurationS(), 4.0);
  for (double t : {0.0, 1.0, 2.5, 4.0}) {
    const Velocity v = scene->Input(t, scene->Start());
    EXPECT_EQ(v.vx_mps, 0.0);
    EXPECT_EQ(v.vy_mps, 0.0);
    EXPECT_EQ(v.omega_dps, -40.0);
  }
}

TEST(ScriptedScenario, ColumnsInAnyOrderWithExtraColumn) {
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(dir, "walk_a.csv",
                                           "# a scripted walk\n"
                                           " omega , note, t ,vy,vx\n"
                                           "10, start, 0, 0.5, 1\n"
                                           "\n"
                                           "-20, turn, 1.5, 0, -1\n"
                                           "# comment between rows\n"
                                           "0, stop, 3, 0, 0\r\n");
  const auto scenario = LoadScriptedScenario(path, {1.0, 2.0, 30.0}, 0.5);
  EXPECT_EQ(scenario->Name(), "walk_a");
  EXPECT_DOUBLE_EQ(scenario->Start().x_m, 1.0);
  EXPECT_DOUBLE_EQ(scenario->Start().y_m, 2.0);
  EXPECT_DOUBLE_EQ(scenario->Start().theta_deg, 30.0);
  EXPECT_DOUBLE_EQ(scenario->DurationS(), 3.5);
  const Pose anywhere{0, 0, 0};
  Velocity v = scenario->Input(-0.1, anywhere);  // before the first row: standing still
  EXPECT_EQ(v.vx_mps, 0.0);
  EXPECT_EQ(v.vy_mps, 0.0);
  EXPECT_EQ(v.omega_dps, 0.0);
  for (double t : {0.0, 0.7, 1.4999}) {
    v = scenario->Input(t, anywhere);
    EXPECT_EQ(v.vx_mps, 1.0) << t;
    EXPECT_EQ(v.vy_mps, 0.5) << t;
    EXPECT_EQ(v.omega_dps, 10.0) << t;
  }
  for (double t : {1.5, 2.0, 2.999}) {
    v = scenario->Input(t, anywhere);
    EXPECT_EQ(v.vx_mps, -1.0) << t;
    EXPECT_EQ(v.vy_mps, 0.0) << t;
    EXPECT_EQ(v.omega_dps, -20.0) << t;
  }
  for (double t : {3.0, 10.0}) {
    v = scenario->Input(t, anywhere);
    EXPECT_EQ(v.vx_mps, 0.0) << t;
    EXPECT_EQ(v.omega_dps, 0.0) << t;
  }
}

TEST(ScriptedScenario, EqualTimesLaterRowWins) {
  const std::string dir = test::ScratchDir();
  const std::string path = test::WriteFile(dir, "same.csv", "t,vx,vy,omega\n0,1,0,0\n1,2,0,0\n1,3,0,0\n");
  const auto scenario = LoadScriptedScenario(path, {});
  EXPECT_EQ(scenario->Input(0.5, {}).vx_mps, 1.0);
  EXPECT_EQ(scenario->Input(1.0, {}).vx_mps, 3.0);
  EXPECT_DOUBLE_EQ(scenario->DurationS(), 1.0);
}

TEST(ScriptedScenario, NumbersFollowTheTextGrammar) {
  // docs/scenes.md, "Numbers in text files and arguments": a leading '+' and
  // blanks around a field are fine; hexadecimal is not a number (strtod read
  // 0x10 as 16).
  const std::string dir = test::ScratchDir();
  const std::string plus = test::WriteFile(dir, "plus.csv", "t,vx,vy,omega\n0, +0.5 ,-.25,+1e1\n");
  const auto scenario = LoadScriptedScenario(plus, {});
  const Velocity v = scenario->Input(0.0, {});
  EXPECT_EQ(v.vx_mps, 0.5);
  EXPECT_EQ(v.vy_mps, -0.25);
  EXPECT_EQ(v.omega_dps, 10.0);
  const std::string hex = test::WriteFile(dir, "hex.csv", "t,vx,vy,omega\n0,0x10,0,0\n");
  EXPECT_EQ(InputErrorOf([&] { LoadScriptedScenario(hex, {}); }),
            hex + ":2: column \"vx\": \"0x10\" is not a number");
  const std::string inf = test::WriteFile(dir, "infinity.csv", "t,vx,vy,omega\n0,0,Infinity,0\n");
  EXPECT_EQ(InputErrorOf([&] { LoadScriptedScenario(inf, {}); }),
            inf + ":2: column \"vy\": \"Infinity\" is not finite");
}

TEST(ScriptedScenario, ErrorsNameFileAndLine) {
  const std::string dir = test::ScratchDir();
  struct Case {
    const char* name;
    const char* text;
    const char* expected;  // after "PATH:"
  };
  const std::vector<Case> cases = {
      {"no_omega.csv", "t,vx,vy\n0,1,0\n", ":1: missing column \"omega\""},
      {"abc.csv", "t,vx,vy,omega\n0,1,0,0\n1,abc,0,0\n", ":3: column \"vx\": \"abc\" is not a number"},
      {"backwards.csv", "t,vx,vy,omega\n0,1,0,0\n1,1,0,0\n0.5,1,0,0\n", ":4: t goes backwards"},
      {"nan.csv", "t,vx,vy,omega\n0,nan,0,0\n", ":2: column \"vx\": \"nan\" is not finite"},
      {"inf.csv", "t,vx,vy,omega\n0,0,0,-inf\n", ":2: column \"omega\": \"-inf\" is not finite"},
      {"huge.csv", "t,vx,vy,omega\n0,1e999,0,0\n", ":2: column \"vx\": \"1e999\" is not finite"},
      {"trailing.csv", "t,vx,vy,omega\n0,1.5x,0,0\n", ":2: column \"vx\": \"1.5x\" is not a number"},
      {"empty_field.csv", "t,vx,vy,omega\n0,,0,0\n", ":2: column \"vx\": empty value"},
      {"fields.csv", "t,vx,vy,omega\n0,1,0,0\n1,1,0\n", ":3: expected 4 fields"},
      {"negative.csv", "# c\nt,vx,vy,omega\n-1,1,0,0\n", ":3: the first row's t is negative"},
      {"no_rows.csv", "t,vx,vy,omega\n# nothing\n", ":2: no data rows"},
      {"empty.csv", "", ":1: no header row"},
      {"duplicate.csv", "t,vx,vy,omega,t\n0,0,0,0,0\n", ":1: duplicate column \"t\""},
  };
  for (const Case& c : cases) {
    const std::string path = test::WriteFile(dir, c.name, c.text);
    const std::string message = InputErrorOf([&] { LoadScriptedScenario(path, {}); });
    EXPECT_EQ(message.rfind(path + c.expected, 0), 0u) << c.name << ": " << message;
  }
  const std::string missing = dir + "/missing.csv";
  EXPECT_EQ(InputErrorOf([&] { LoadScriptedScenario(missing, {}); }), missing + ": cannot open (missing file)");
  const std::string good = test::WriteFile(dir, "good.csv", "t,vx,vy,omega\n0,0,0,0\n");
  EXPECT_NE(InputErrorOf([&] { LoadScriptedScenario(good, {}, -1.0); }), "");
}

// Integrates a scenario with Euler steps and no walls.
Pose Integrate(const Scenario& scenario, double dt, double duration_s) {
  Pose pose = scenario.Start();
  for (double t = 0.0; t < duration_s; t += dt) {
    const Velocity v = scenario.Input(t, pose);
    pose.x_m += v.vx_mps * dt;
    pose.y_m += v.vy_mps * dt;
    pose.theta_deg = WrapDegrees(pose.theta_deg + v.omega_dps * dt);
  }
  return pose;
}

TEST(WaypointScenario, StartAndDuration) {
  const auto scenario = MakeWaypointScenario({{0, 0, 0}, {0, 2, 0}, {2, 2, 0}}, 0.5, 45.0);
  EXPECT_EQ(scenario->Name(), "waypoints");
  EXPECT_DOUBLE_EQ(scenario->Start().x_m, 0.0);
  EXPECT_DOUBLE_EQ(scenario->Start().y_m, 0.0);
  EXPECT_NEAR(scenario->Start().theta_deg, 90.0, 1e-12);  // toward the second waypoint
  // 4 m at 0.5 m/s, one 90° turn at 45°/s, 1 s margin.
  EXPECT_NEAR(scenario->DurationS(), 8.0 + 2.0 + 1.0, 1e-12);
}

TEST(WaypointScenario, SquarePathEndsAtTheLastWaypoint) {
  const std::vector<Pose> square = {{1, 1, 0}, {3, 1, 0}, {3, 3, 0}, {1, 3, 0}, {1, 1, 0}};
  const auto scenario = MakeWaypointScenario(square);
  EXPECT_NEAR(scenario->Start().theta_deg, 0.0, 1e-12);
  EXPECT_NEAR(scenario->DurationS(), 8.0 / 0.83 + 270.0 / 90.0 + 1.0, 1e-9);
  for (double dt : {1.0 / 90.0, 0.01, 0.05}) {
    // The walk must get round the whole square (not stop at once because the
    // last waypoint is also the first).
    const Pose halfway = Integrate(*scenario, dt, scenario->DurationS() / 2.0);
    EXPECT_GT(std::hypot(halfway.x_m - 1.0, halfway.y_m - 1.0), 1.0) << dt;
    const Pose end = Integrate(*scenario, dt, scenario->DurationS());
    EXPECT_LT(std::hypot(end.x_m - 1.0, end.y_m - 1.0), 0.1) << dt << ": " << end.x_m << ", " << end.y_m;
    // Standing still there.
    const Velocity v = scenario->Input(scenario->DurationS(), end);
    EXPECT_EQ(v.vx_mps, 0.0);
    EXPECT_EQ(v.vy_mps, 0.0);
    EXPECT_EQ(v.omega_dps, 0.0);
  }
}

TEST(WaypointScenario, PassesThroughEachWaypoint) {
  const std::vector<Pose> path = {{0, 0, 0}, {2, 0, 0}, {2, 1.5, 0}, {0.5, 0.5, 0}};
  const auto scenario = MakeWaypointScenario(path, 0.83, 90.0);
  const double dt = 0.01;
  std::vector<double> closest(path.size(), 1e9);
  Pose pose = scenario->Start();
  for (double t = 0.0; t < scenario->DurationS(); t += dt) {
    for (std::size_t i = 0; i < path.size(); ++i) {
      closest[i] = std::min(closest[i], std::hypot(pose.x_m - path[i].x_m, pose.y_m - path[i].y_m));
    }
    const Velocity v = scenario->Input(t, pose);
    EXPECT_LE(std::hypot(v.vx_mps, v.vy_mps), 0.83 + 1e-12);
    EXPECT_LE(std::abs(v.omega_dps), 90.0 + 1e-12);
    pose.x_m += v.vx_mps * dt;
    pose.y_m += v.vy_mps * dt;
    pose.theta_deg = WrapDegrees(pose.theta_deg + v.omega_dps * dt);
  }
  for (std::size_t i = 0; i < path.size(); ++i) EXPECT_LT(closest[i], 0.06) << i;
  EXPECT_LT(std::hypot(pose.x_m - 0.5, pose.y_m - 0.5), 0.06);
}

TEST(WaypointScenario, TurnsTheShorterWayBeforeWalking) {
  const auto scenario = MakeWaypointScenario({{0, 0, 0}, {1, 0, 0}}, 0.83, 90.0);
  // Facing 120° with the target at 0°: turn clockwise, at the full rate, and
  // do not walk (120° off: cos < 0).
  Velocity v = scenario->Input(0.0, {0, 0, 120.0});
  EXPECT_EQ(v.omega_dps, -90.0);
  EXPECT_EQ(v.vx_mps, 0.0);
  EXPECT_EQ(v.vy_mps, 0.0);
  // Facing 300° (60° off, counter-clockwise is shorter): half speed along the heading.
  v = scenario->Input(0.0, {0, 0, 300.0});
  EXPECT_EQ(v.omega_dps, 90.0);
  EXPECT_NEAR(v.vx_mps, 0.83 * 0.5 * 0.5, 1e-12);
  EXPECT_NEAR(v.vy_mps, -0.83 * 0.5 * std::sqrt(3.0) / 2.0, 1e-12);
  // Facing 20°: full speed along the heading.
  v = scenario->Input(0.0, {0, 0, 20.0});
  EXPECT_LT(v.omega_dps, 0.0);
  EXPECT_NEAR(std::hypot(v.vx_mps, v.vy_mps), 0.83, 1e-12);
}

TEST(WaypointScenario, RejectsBadArguments) {
  EXPECT_THROW(MakeWaypointScenario({}), InputError);
  EXPECT_THROW(MakeWaypointScenario({{0, 0, 0}, {1, 0, 0}}, 0.0), InputError);
  EXPECT_THROW(MakeWaypointScenario({{0, 0, 0}, {1, 0, 0}}, 1.0, -5.0), InputError);
  EXPECT_THROW(MakeWaypointScenario({{0, 0, 0}, {std::nan(""), 0, 0}}), InputError);
}

TEST(RandomWalk, SameSeedSameInputs) {
  const Pose start{1.0, 1.0, 45.0};
  const auto a = MakeRandomWalk(start, 7, 10.0, 1.2, 60.0, 0.5);
  const auto b = MakeRandomWalk(start, 7, 10.0, 1.2, 60.0, 0.5);
  const auto c = MakeRandomWalk(start, 8, 10.0, 1.2, 60.0, 0.5);
  EXPECT_DOUBLE_EQ(a->DurationS(), 10.0);
  EXPECT_DOUBLE_EQ(a->Start().theta_deg, 45.0);
  int differ = 0;
  for (int i = 0; i < 100; ++i) {
    const double t = 0.1 * i;
    const Pose pose{1.0, 1.0, 3.6 * i};
    const Velocity va = a->Input(t, pose), vb = b->Input(t, pose), vc = c->Input(t, pose);
    EXPECT_EQ(va.vx_mps, vb.vx_mps);
    EXPECT_EQ(va.vy_mps, vb.vy_mps);
    EXPECT_EQ(va.omega_dps, vb.omega_dps);
    if (va.vx_mps != vc.vx_mps || va.vy_mps != vc.vy_mps || va.omega_dps != vc.omega_dps) ++differ;
    // Speed along the pose's heading, within the limits.
    const double speed = std::hypot(va.vx_mps, va.vy_mps);
    EXPECT_LE(speed, 1.2);
    EXPECT_LE(std::abs(va.omega_dps), 60.0);
    if (speed > 1e-9) {
      EXPECT_NEAR(std::atan2(va.vy_mps, va.vx_mps), std::atan2(std::sin(pose.theta_deg * kPi / 180.0),
                                                                std::cos(pose.theta_deg * kPi / 180.0)),
                  1e-9);
    }
  }
  EXPECT_GT(differ, 90);
}

TEST(RandomWalk, PiecewiseConstantSegments) {
  const auto walk = MakeRandomWalk({}, 42, 4.0, 1.0, 45.0, 0.5);
  const Pose pose{0, 0, 0};
  int changes = 0;
  for (int segment = 0; segment < 8; ++segment) {
    const Velocity first = walk->Input(0.5 * segment, pose);
    const Velocity last = walk->Input(0.5 * segment + 0.49, pose);
    EXPECT_EQ(first.vx_mps, last.vx_mps);
    EXPECT_EQ(first.omega_dps, last.omega_dps);
    if (segment > 0 && walk->Input(0.5 * segment - 0.01, pose).omega_dps != first.omega_dps) ++changes;
  }
  EXPECT_EQ(changes, 7);
  EXPECT_THROW(MakeRandomWalk({}, 1, 0.0), InputError);
  EXPECT_THROW(MakeRandomWalk({}, 1, 4.0, -1.0), InputError);
  EXPECT_THROW(MakeRandomWalk({}, 1, 4.0, 1.0, 45.0, 0.0), InputError);
}

}  // namespace
}  // namespace gf
