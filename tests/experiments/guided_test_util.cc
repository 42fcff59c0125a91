#include "tests/experiments/guided_test_util.h"

#include <torch/torch.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <system_error>
#include <vector>

#include "diffusion/network_denoiser.h"
#include "occupancy/log_input.h"
#include "occupancy/occupancy_training.h"
#include "occupancy/unet_model.h"
#include "scenarios/scenario_generator.h"

namespace g2dp::guided_testing {

namespace {

// The folders TempDir made, removed when the test process exits.
struct ProcessTempDirs {
  std::vector<std::filesystem::path> dirs;
  ~ProcessTempDirs() {
    std::error_code ignored;
    for (const std::filesystem::path& dir : dirs) std::filesystem::remove_all(dir, ignored);
  }
};

ProcessTempDirs& TempDirs() {
  static ProcessTempDirs dirs;
  return dirs;
}

}  // namespace

std::string TempDir(const std::string& name) {
  // ctest runs each test in its own process, several at once: the pid keeps them apart.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  TempDirs().dirs.push_back(dir);
  return dir.string();
}

void WriteRandomDenoiser(const std::string& dir, bool history, int seed) {
  torch::manual_seed(seed);
  DenoiserNetOptions options;
  options.hidden(32).heads(2).decoder_layers(1).mlp_ratio(2);
  FeatureOptions features;
  features.neighbour_history = history;
  options.features(features);
  DenoiserNet net(options);
  torch::NoGradGuard no_grad;
  for (torch::Tensor& p : net->parameters()) p.normal_(0.0, 0.05);
  SaveDenoiserCheckpoint(net, dir);
}

void WriteRandomUNet(const std::string& dir, int seed) {
  torch::manual_seed(seed);
  OccupancyTrainConfig config;
  config.model.raster.grid.size_x = config.model.raster.grid.size_y = 64;
  config.model.raster.grid.resolution = 1.0;
  config.model.raster.grid.origin_x = config.model.raster.grid.origin_y = -32.0;
  config.model.unet.base_channels = 4;
  config.model.unet.levels = 1;
  UNet net(UNetInputChannels(config.model.raster), config.model.num_slices, config.model.unet);
  std::filesystem::create_directories(dir);
  torch::save(net, dir + "/model.pt");
  std::ofstream(dir + "/config.yaml") << WriteOptions(config) << "\n";
}

const Checkpoints& SharedCheckpoints() {
  static const Checkpoints* checkpoints = [] {
    const std::string root = TempDir("g2dp_guided");
    auto* c = new Checkpoints{root + "/denoiser", root + "/dagger", root + "/unet"};
    WriteRandomDenoiser(c->denoiser, true, 1);
    WriteRandomDenoiser(c->dagger, false, 2);
    WriteRandomUNet(c->unet, 3);
    return c;
  }();
  return *checkpoints;
}

ConfigNode CheckpointOverrides(const std::string& planner) {
  const Checkpoints& c = SharedCheckpoints();
  const std::string file =
      std::string(G2DP_SOURCE_DIR) + "/experiments/configs/guidance/" + planner + ".yaml";
  const ConfigNode config =
      std::filesystem::exists(file) ? ConfigNode::FromFile(file) : ConfigNode();
  const auto value = [&config](const char* key) {
    return config.Has(key) ? config.yaml()[key].as<std::string>() : std::string();
  };
  ConfigNode node;
  node.ApplyOverride("diffusion.checkpoint=" +
                     (value("model") == "dagger" ? c.dagger : c.denoiser));
  if (value("occupancy") == "unet")
    node.ApplyOverride("occupancy_options.unet.checkpoint=" + c.unet);
  return node;
}

const Scenario& SharedScenario() {
  static const Scenario* scenario = new Scenario(
      SimulateScenario(GeneratorOptions(), "high_magnitude_speed", "guided_test", 3).scenario);
  return *scenario;
}

PlannerInput SharedInput() {
  const Scenario& s = SharedScenario();
  return LogPlannerInput(s, s.start_frame() + 10);
}

void UseSourceGuidanceConfigs() {
  setenv("G2DP_GUIDANCE_CONFIG_DIR", G2DP_SOURCE_DIR "/experiments/configs/guidance", 1);
}

// A 2-lane straight road along +x, the ego on lane 1 at 8 m/s, a parked car ahead on its lane.
Scenario StraightRoadScenario(const std::string& id) {
  Scenario s;
  s.id = id;
  s.type = "following_lane_with_lead";
  s.history_frames = 5;
  s.num_frames = 36;
  for (int i = 0; i < 2; ++i) {
    Lane lane;
    lane.id = i + 1;
    const double y = -1.75 - 3.5 * i;
    lane.centerline = Polyline({{0, y}, {200, y}});
    lane.left_boundary = {{0, y + 1.75}, {200, y + 1.75}};
    lane.right_boundary = {{0, y - 1.75}, {200, y - 1.75}};
    lane.speed_limit = 15.0;
    s.map.lanes.push_back(lane);
  }
  s.map.lanes[0].right_neighbor = 2;
  s.map.lanes[1].left_neighbor = 1;
  s.map.drivable_area = {{{0, -7}, {200, -7}, {200, 0}, {0, 0}}};
  s.map.BuildIndex();
  Agent parked;
  parked.id = 7;
  parked.type = AgentType::kStaticObject;
  for (int k = 0; k < s.num_frames; ++k) {
    const double t = s.TimeOf(k);
    parked.states.push_back({60, -1.75, 0, 0, 0, true});
    EgoState e;
    e.time = t;
    e.pose = Pose2{10 + 8 * t, -1.75, 0};
    e.vx = 8;
    s.expert_log.push_back(e);
  }
  s.agents = {parked};
  s.ego_initial = s.expert_log[s.start_frame()];
  s.route.lane_ids = {1};
  s.route.goal = Pose2{190, -1.75, 0};
  return s;
}

}  // namespace g2dp::guided_testing
