// Inputs for the guided-planner tests: randomly initialised denoiser and occupancy U-Net
// checkpoints in a temporary folder (no trained weights needed), a generated scenario, and the
// overrides that point a named guidance config at those checkpoints.
#pragma once

#include <string>

#include "core/config.h"
#include "core/planner.h"
#include "core/scenario.h"

namespace g2dp::guided_testing {

// A fresh folder <temp>/<name>_<pid> (removed and recreated): ctest runs tests as parallel
// processes, so a folder without the pid would be rewritten under another test's feet. The folder
// is removed when the process exits.
std::string TempDir(const std::string& name);

// A small randomly initialised DenoiserNet (hidden 32, 1 decoder layer) saved with
// SaveDenoiserCheckpoint into `dir`; `history` false gives the G2DP-dagger feature layout.
void WriteRandomDenoiser(const std::string& dir, bool history, int seed);

// A randomly initialised occupancy U-Net (base_channels 4, 1 level) on a 64 x 64 grid at 1 m
// around the ego, written as `g2dp train occupancy` would (config.yaml + model.pt).
void WriteRandomUNet(const std::string& dir, int seed);

// Checkpoints shared by the tests of one process: <temp>/g2dp_guided_<pid>/{denoiser, dagger,
// unet}, removed when the process exits.
struct Checkpoints {
  std::string denoiser, dagger, unet;
};
const Checkpoints& SharedCheckpoints();

// Planner overrides for the named config of the source tree: diffusion.checkpoint (the dagger
// one for files whose model is dagger) and, for files whose occupancy is unet,
// occupancy_options.unet.checkpoint.
ConfigNode CheckpointOverrides(const std::string& planner);

// A generated high-speed scenario (deterministic) and the input at its start frame + 10.
const Scenario& SharedScenario();
PlannerInput SharedInput();

// Points $G2DP_GUIDANCE_CONFIG_DIR at the source tree's experiments/configs/guidance.
void UseSourceGuidanceConfigs();

// A 2-lane straight road along +x (36 frames), the ego on lane 1 at 8 m/s, a parked car ahead on
// its lane: a cheap scenario for command and runner tests.
Scenario StraightRoadScenario(const std::string& id);

}  // namespace g2dp::guided_testing
