#include "guidefield/planners/owning_planner.h"

#include "internal/check.h"

namespace gf {

OwningPlanner::OwningPlanner(std::unique_ptr<FieldSource> source, const PlannerBuilder& build)
    : source_(std::move(source)) {
  GF_CHECK(source_ != nullptr);
  planner_ = build(*source_);
  GF_CHECK(planner_ != nullptr);
}

OwningPlanner::OwningPlanner(std::unique_ptr<FieldSource> source, std::unique_ptr<FieldSource> exact,
                             const AnchoredPlannerBuilder& build)
    : source_(std::move(source)), exact_(std::move(exact)) {
  GF_CHECK(source_ != nullptr && exact_ != nullptr);
  planner_ = build(*source_, *exact_);
  GF_CHECK(planner_ != nullptr);
}

}  // namespace gf
