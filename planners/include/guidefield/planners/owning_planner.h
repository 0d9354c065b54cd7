// guidefield — a planner that owns the field source it plans on.
//
// Planners refer to their FieldSource and do not own it, so that many may
// share one. Code that makes planners on demand — one per walk of a batch,
// each with a private cache so that the batch is deterministic on any
// thread count — needs the pair to live and die together.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "guidefield/field/field_source.h"
#include "guidefield/planners/planner.h"

namespace gf {

// Builds a planner over a source that outlives it.
using PlannerBuilder = std::function<std::unique_ptr<Planner>(const FieldSource& source)>;
// Builds a planner over a fast source and an exact one (LookaheadPlanner's
// anchored planning), both outliving it.
using AnchoredPlannerBuilder =
    std::function<std::unique_ptr<Planner>(const FieldSource& source, const FieldSource& exact)>;

class OwningPlanner final : public Planner {
 public:
  // Builds the planner with `build(*source)`; `source` must not be null.
  OwningPlanner(std::unique_ptr<FieldSource> source, const PlannerBuilder& build);
  // Builds the planner with `build(*source, *exact)`; neither may be null.
  OwningPlanner(std::unique_ptr<FieldSource> source, std::unique_ptr<FieldSource> exact,
                const AnchoredPlannerBuilder& build);
  std::string Name() const override { return planner_->Name(); }
  PlannerOutput Step(const PlannerState& state, const Velocity& input) override {
    return planner_->Step(state, input);
  }
  void Reset() override { planner_->Reset(); }
  const Planner& Inner() const { return *planner_; }

 private:
  std::unique_ptr<FieldSource> source_;  // declared first: destroyed after the planner
  std::unique_ptr<FieldSource> exact_;   // null unless the planner is anchored
  std::unique_ptr<Planner> planner_;
};

}  // namespace gf
