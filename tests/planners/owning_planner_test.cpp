#include "guidefield/planners/owning_planner.h"

#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "test_fields.h"

namespace gf {
namespace {

// Records what it was asked and whether it is still alive.
struct Probe {
  const FieldSource* source_seen = nullptr;
  int steps = 0, resets = 0;
  bool source_destroyed = false;
};

class ProbeSource final : public FieldSource {
 public:
  explicit ProbeSource(Probe* probe) : probe_(probe) {}
  ~ProbeSource() override { probe_->source_destroyed = true; }
  std::string Name() const override { return "probe-source"; }
  FieldValue Value(const Pose&) const override { return {}; }
  FieldGradient Gradient(const Pose&) const override { return {}; }

 private:
  Probe* probe_;
};

class ProbePlanner final : public Planner {
 public:
  ProbePlanner(const FieldSource& source, Probe* probe) : probe_(probe) { probe_->source_seen = &source; }
  ~ProbePlanner() override { EXPECT_FALSE(probe_->source_destroyed) << "the source died before its planner"; }
  std::string Name() const override { return "probe-planner"; }
  PlannerOutput Step(const PlannerState&, const Velocity& input) override {
    ++probe_->steps;
    PlannerOutput out;
    out.output = {input.vx_mps + 1.0, input.vy_mps, input.omega_dps};
    return out;
  }
  void Reset() override { ++probe_->resets; }

 private:
  Probe* probe_;
};

TEST(OwningPlanner, BuildsOverItsSourcePassesCallsThroughAndOutlivesNothing) {
  Probe probe;
  auto source = std::make_unique<ProbeSource>(&probe);
  const FieldSource* source_address = source.get();
  {
    OwningPlanner planner(std::move(source), [&](const FieldSource& s) {
      return std::make_unique<ProbePlanner>(s, &probe);
    });
    EXPECT_EQ(probe.source_seen, source_address);
    EXPECT_EQ(planner.Name(), "probe-planner");
    const PlannerOutput out = planner.Step(PlannerState({1.0, 2.0, 3.0}, 0.0), {0.25, -0.5, 4.0});
    EXPECT_EQ(out.output.vx_mps, 1.25);
    EXPECT_EQ(out.output.vy_mps, -0.5);
    EXPECT_EQ(out.output.omega_dps, 4.0);
    planner.Reset();
    EXPECT_EQ(probe.steps, 1);
    EXPECT_EQ(probe.resets, 1);
    EXPECT_FALSE(probe.source_destroyed);
  }
  EXPECT_TRUE(probe.source_destroyed);  // owned, and destroyed after the planner
}

}  // namespace
}  // namespace gf
