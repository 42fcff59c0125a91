// Generates one scenario of a given type: draws the scene from the type's builder, simulates
// traffic and the expert jointly for history + 15 s, turns the logs into a Scenario, and accepts
// it only when it passes validation (validation.h), the generator's own checks
// (scenario_checks.h) and the type's situation check; otherwise it retries with the next
// attempt's seed DeriveSeed(seed, id, attempt). The result depends only on (seed, id, type).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "scenarios/domain_randomization.h"
#include "scenarios/scene_builder.h"

namespace g2dp {

struct GeneratorOptions {
  double duration = 15.0;   // s after the start frame
  int history_frames = 20;  // 2 s at 0.1 s
  double dt = 0.1;
  double imperfect_expert_share = 0.05;  // share of expert logs that are imperfect (tagged)
  double imperfect_agent_share = 0.1;
  double difficulty = 0.0;  // 0 ordinary scenes, 1 the hard pool
  int max_attempts = 16;
  DomainRandomization randomization;  // identity by default

  template <typename V>
  void Visit(V& v) {
    v("duration", duration, "scenario length after the start frame (s)");
    v("history_frames", history_frames, "frames of history before the start");
    v("dt", dt, "time step (s)");
    v("imperfect_expert_share", imperfect_expert_share, "share of imperfect expert logs");
    v("imperfect_agent_share", imperfect_agent_share, "share of imperfect agents");
    v("difficulty", difficulty, "0 ordinary, 1 hard (denser, faster, later)");
    v("max_attempts", max_attempts, "draws per scenario before giving up");
    v("randomization", randomization, "procedural domain randomisation (identity by default)");
  }
  bool IsValid(std::string* error) const;
  int num_frames() const;
};

struct GeneratedScenario {
  Scenario scenario;
  ScenarioFacts facts;
  int attempts = 0;
  std::vector<std::string> rejected;  // why earlier attempts were rejected
};

class GenerationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws GenerationError naming the type, id and the last reasons when every attempt fails,
// std::invalid_argument for an unknown type.
GeneratedScenario GenerateScenario(const GeneratorOptions& options, const std::string& type,
                                   const std::string& id, std::uint64_t seed);

// One attempt without the acceptance checks (tests and debugging).
GeneratedScenario SimulateScenario(const GeneratorOptions& options, const std::string& type,
                                   const std::string& id, std::uint64_t attempt_seed);

// Problems of a simulated scenario (validation, generator checks, situation check).
std::vector<std::string> AcceptanceProblems(const GeneratedScenario& generated);

}  // namespace g2dp
