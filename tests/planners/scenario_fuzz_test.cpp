// Fuzzing the planners' file loaders (fuzz/fuzz_driver.h): the scripted
// scenario CSV and the guidance options JSON. As tests/fuzz/loaders_fuzz_test.cpp.

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "fuzz/fuzz_driver.h"
#include "guidefield/planners/guidance.h"
#include "guidefield/planners/scenario.h"

namespace gf {
namespace {

constexpr std::size_t kCases = 2000;

bool Finite(const Velocity& v) { return std::isfinite(v.vx_mps) && std::isfinite(v.vy_mps) && std::isfinite(v.omega_dps); }

// A scenario that loads has a finite, non-negative duration, starts where it
// was told, and gives finite input throughout (scenario.h).
fuzz::Target ScenarioCsv() {
  return {"scenario_csv",
          [](const std::string& path) {
            const Pose start{1.0, 2.0, 30.0};
            const auto scenario = LoadScriptedScenario(path, start, 0.5);
            const double duration = scenario->DurationS();
            if (!(std::isfinite(duration) && duration >= 0.0)) return std::string("a duration not finite and >= 0");
            const Pose s = scenario->Start();
            if (s.x_m != start.x_m || s.y_m != start.y_m || s.theta_deg != start.theta_deg) {
              return std::string("another start pose than given");
            }
            for (double t : {-1.0, 0.0, 0.5 * duration, duration, duration + 1.0}) {
              if (!Finite(scenario->Input(t, start))) return "a non-finite input at t = " + std::to_string(t);
            }
            return std::string();
          },
          "", {}};
}

// Options that load are valid options (guidance.h: Validate refuses a
// non-finite value or a negative gain).
fuzz::Target GuidanceJson() {
  return {"guidance_json",
          [](const std::string& path) {
            const GuidanceOptions options = GuidanceOptions::LoadJson(path);
            try {
              options.Validate("loaded");
            } catch (const std::exception& e) {
              return std::string("loaded options fail Validate: ") + e.what();
            }
            return std::string();
          },
          "", {}};
}

GF_FUZZ_TESTS(ScenarioCsv, ScenarioCsv, kCases)
GF_FUZZ_TESTS(GuidanceJson, GuidanceJson, kCases)

}  // namespace
}  // namespace gf
