// Refiner statuses, summaries, request checks, the `none` refiner and config-driven creation.
#include "refine/refiner.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace g2dp {
namespace {

struct StatusName {
  RefineStatus status;
  const char* name;
};
constexpr StatusName kStatusNames[] = {
    {RefineStatus::kSuccess, "success"},
    {RefineStatus::kApproximate, "approximate"},
    {RefineStatus::kBudgetExceeded, "budget_exceeded"},
    {RefineStatus::kFailed, "failed"},
    {RefineStatus::kInvalidInput, "invalid_input"},
    {RefineStatus::kSkipped, "skipped"},
};

bool FinitePoses(const Trajectory& t) {
  for (const Pose2& p : t.poses) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.heading)) return false;
  }
  return true;
}

}  // namespace

const char* RefineStatusToString(RefineStatus status) {
  for (const StatusName& entry : kStatusNames) {
    if (entry.status == status) return entry.name;
  }
  return "unknown";
}

RefineStatus StringToRefineStatus(const std::string& name) {
  std::vector<std::string> names;
  for (const StatusName& entry : kStatusNames) {
    if (name == entry.name) return entry.status;
    names.push_back(entry.name);
  }
  throw std::invalid_argument("unknown refine status '" + name + "'" + DidYouMean(name, names) +
                              "; known: " + JoinNames(names));
}

bool RefineSummary::ok() const {
  return status == RefineStatus::kSuccess || status == RefineStatus::kApproximate ||
         status == RefineStatus::kBudgetExceeded || status == RefineStatus::kSkipped;
}

std::string RefineSummary::BriefReport() const {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), "%s: %s%s%s%s %d it %.2f ms obj %.4g->%.4g viol %.2g",
                refiner.c_str(), RefineStatusToString(status), solver_status.empty() ? "" : " (",
                solver_status.c_str(), solver_status.empty() ? "" : ")", iterations, time_ms,
                objective_before, objective_after, constraint_violation);
  std::string report = buffer;
  if (!budget.empty()) report += " budget " + budget;
  if (warm_start == "previous") report += " from previous";
  if (!winner_name.empty()) {
    report += " winner " + winner_name + " of " + std::to_string(num_candidates);
  }
  if (!energy_breakdown.empty()) report += " energy " + energy_breakdown;
  if (returned_input) report += " [input returned: " + fallback_reason + "]";
  return report;
}

RefineResult ReturnInput(const RefineRequest& request, std::string_view refiner,
                         RefineStatus status, const std::string& reason) {
  RefineResult result;
  if (request.sample) result.trajectory = *request.sample;
  result.summary.refiner = std::string(refiner);
  result.summary.status = status;
  result.summary.returned_input = true;
  result.summary.fallback_reason = reason;
  return result;
}

bool ValidateRequest(const RefineRequest& request, std::string_view refiner, RefineResult* result) {
  std::string reason;
  if (!request.sample) {
    reason = "no sample trajectory";
  } else if (!request.input) {
    reason = "no planner input";
  } else if (request.sample->size() < 2 || !(request.sample->dt > 0.0)) {
    reason = "sample has " + std::to_string(request.sample->size()) + " poses, dt " +
             std::to_string(request.sample->dt) + " (need >= 2 poses and dt > 0)";
  } else if (!FinitePoses(*request.sample)) {
    reason = "sample has non-finite poses";
  } else if (request.energy != nullptr) {
    for (const WeightedSum::Entry& e : request.energy->terms()) {
      if (!e.term || !std::isfinite(e.weight)) {
        reason = "null energy term or non-finite weight";
        break;
      }
    }
  }
  if (reason.empty()) return true;
  *result = ReturnInput(request, refiner, RefineStatus::kInvalidInput, reason);
  return false;
}

RefineResult NoneRefiner::Refine(const RefineRequest& request) {
  RefineResult result;
  if (!ValidateRequest(request, name(), &result)) return result;
  result = ReturnInput(request, name(), RefineStatus::kSkipped, "");
  result.summary.returned_input = true;
  result.summary.winner_name = "sample";
  return result;
}

RefinerRegistry MakeRefinerRegistry() {
  RefinerRegistry registry("refiner");
  RegisterBuiltinRefiners(registry);
  return registry;
}

std::unique_ptr<Refiner> CreateRefiner(const RefinerRegistry& registry, const ConfigNode& node) {
  std::string type = "none";
  if (node.Has("type")) type = config_internal::ReadScalar<std::string>(node, "type");
  std::vector<std::string> known = registry.Names();
  known.push_back("type");
  known.push_back("energy");  // the objective's energy terms, built by the composition root
  for (const std::string& key : node.Keys()) {
    bool found = false;
    for (const std::string& k : known) found = found || k == key;
    if (!found) {
      throw ConfigError(node.Where(key) + " is not a known option" + DidYouMean(key, known) +
                        "; known: " + JoinNames(known));
    }
  }
  return registry.Create(type, node.Child(type));
}

}  // namespace g2dp
