#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "occupancy/constant_velocity_predictor.h"
#include "occupancy/cost_volume_builder.h"
#include "occupancy/log_input.h"
#include "occupancy/occupancy_predictor.h"
#include "occupancy/occupancy_training.h"
#include "occupancy/unet_model.h"
#include "tests/occupancy/scene_util.h"

namespace g2dp {
namespace {

namespace fs = std::filesystem;

OccupancyModelConfig SmallModel() {
  OccupancyModelConfig m;
  m.raster.grid.size_x = 48;
  m.raster.grid.size_y = 40;
  m.raster.grid.resolution = 1.0;
  m.raster.grid.origin_x = -16.0;
  m.raster.grid.origin_y = -20.0;
  m.num_slices = 10;
  m.slice_dt = 0.2;
  m.unet.base_channels = 8;
  return m;
}

// A few scenarios with cars driving along both lanes at different speeds.
std::vector<Scenario> TrafficScenarios(int count) {
  std::vector<Scenario> out;
  for (int k = 0; k < count; ++k) {
    Scenario s = occupancy_test::StraightRoadScenario(60, 5.0);
    s.id = "traffic_" + std::to_string(k);
    for (int a = 0; a < 3; ++a) {
      s.agents.push_back(occupancy_test::ConstantVelocityAgent(
          s, a + 1, AgentType::kVehicle, -10.0 + 9.0 * a + 2.0 * k, (a % 2) * 3.5,
          3.0 + 2.0 * a + k, 0.0, 0.0));
    }
    out.push_back(s);
  }
  return out;
}

TEST(UNetTest, ForwardShapesAtOddAndEvenSizes) {
  torch::set_num_threads(2);
  const OccupancyModelConfig m = SmallModel();
  UNet net(UNetInputChannels(m.raster), m.num_slices, m.unet);
  for (auto [h, w] : std::vector<std::pair<int, int>>{{40, 48}, {37, 51}}) {
    const torch::Tensor y = net->forward(torch::zeros({2, UNetInputChannels(m.raster), h, w}));
    EXPECT_EQ(y.sizes(), (std::vector<int64_t>{2, m.num_slices, h, w}));
  }
  // The output bias starts at the prior: a zero input predicts O = prior everywhere.
  const torch::Tensor o = torch::sigmoid(net->forward(torch::zeros({1, 28, 40, 48})));
  EXPECT_NEAR(o.mean().item<double>(), m.unet.prior, 0.01);
  EXPECT_EQ(UNetInputChannels(m.raster), 4 * 5 + 8);
}

TEST(UNetTest, SamplesHoldRastersAndOracleLabels) {
  const OccupancyModelConfig m = SmallModel();
  const std::vector<Scenario> scenarios = TrafficScenarios(1);
  const auto refs = EnumerateOccupancySamples(scenarios, m, 10);
  // Frames 20, 30, ..., up to last frame 80 minus the 20-frame horizon.
  ASSERT_EQ(refs.size(), 5u);
  EXPECT_EQ(refs.back().frame, 60);
  OccupancySampleBuilder builder(m);
  std::vector<float> input(builder.input_planes() * builder.cells());
  std::vector<float> label(m.num_slices * builder.cells());
  builder.Build(scenarios[0], refs[0].frame, input.data(), label.data());
  double current = 0.0, future = 0.0;
  const size_t now_plane = 4;  // vehicle channel, last history raster
  for (int c = 0; c < builder.cells(); ++c) {
    current += input[now_plane * builder.cells() + c];
    future += label[(m.num_slices - 1) * builder.cells() + c];
  }
  EXPECT_GT(current, 10.0);  // cars of 9 m^2 on a 1 m grid
  EXPECT_GT(future, 10.0);
}

TEST(UNetTest, AFewTrainingStepsLowerTheLossAndTheRunResumes) {
  OccupancyTrainConfig config;
  config.model = SmallModel();
  config.train.output = (fs::temp_directory_path() / "g2dp_occ_train_test").string();
  fs::remove_all(config.train.output);
  config.model.raster.grid.size_x = 32;
  config.model.raster.grid.size_y = 24;
  config.model.raster.grid.origin_y = -12.0;
  config.train.epochs = 2;
  config.train.steps_per_epoch = 10;
  config.train.batch_size = 2;
  config.train.frame_stride = 100;  // one sample per scenario: the steps fit one batch
  config.train.log_every = 5;
  config.train.learning_rate = 1e-2;
  config.train.max_val_samples = 4;
  const std::vector<Scenario> train = TrafficScenarios(2), val = TrafficScenarios(1);
  std::ostringstream log;
  const OccupancyTrainResult r = TrainOccupancyUNet(config, train, val, log);
  EXPECT_EQ(r.epochs_done, 2);
  EXPECT_EQ(r.steps, 20);
  EXPECT_LT(r.last_train_loss, 0.7 * r.first_train_loss) << log.str();
  EXPECT_NE(log.str().find("ETA"), std::string::npos);
  for (const char* file : {"config.yaml", "model.pt", "optimizer.pt", "state.json", "metrics.json",
                           "loss_curve.csv"}) {
    EXPECT_TRUE(fs::exists(fs::path(config.train.output) / file)) << file;
  }
  // One more epoch resumes after epoch 2 instead of starting over.
  config.train.epochs = 3;
  std::ostringstream log2;
  const OccupancyTrainResult resumed = TrainOccupancyUNet(config, train, val, log2);
  EXPECT_TRUE(resumed.resumed);
  EXPECT_EQ(resumed.epochs_done, 3);
  EXPECT_EQ(resumed.steps, 30);
  ASSERT_EQ(resumed.last_val_metrics.size(), 2u);  // 1 s and 2 s are within the 2 s horizon
  EXPECT_GT(resumed.last_val_metrics[0].average_precision, 0.0);
  std::ifstream curve(fs::path(config.train.output) / "loss_curve.csv");
  int rows = 0;
  for (std::string line; std::getline(curve, line);) ++rows;
  EXPECT_EQ(rows, 1 + 3 * 2 + 3);  // header, 2 train rows and 1 val row per epoch

  // The checkpoint serves as the `unet` predictor.
  OccupancyPredictorRegistry registry("occupancy predictor");
  RegisterBuiltinOccupancyPredictors(registry);
  auto unet = registry.Create("unet", ConfigNode::FromString("checkpoint: " + config.train.output));
  EXPECT_EQ(unet->grid().size_x, 32);
  EXPECT_EQ(unet->num_slices(), 10);
  std::vector<float> occ;
  const PlannerInput input = [&] {
    PlannerInput in;
    in.frame = 30;
    in.ego = train[0].expert_log[30];
    in.map = &train[0].map;
    in.route = &train[0].route;
    return in;
  }();
  unet->Predict(input, &occ);
  ASSERT_EQ(occ.size(), 10u * 32 * 24);
  for (float p : occ) {
    ASSERT_GE(p, 0.0f);
    ASSERT_LE(p, 1.0f);
  }
  // A different model in the same folder is refused instead of silently mixing checkpoints.
  config.model.unet.base_channels = 4;
  std::ostringstream log3;
  EXPECT_THROW(TrainOccupancyUNet(config, train, val, log3), std::runtime_error);
  fs::remove_all(config.train.output);
}

TEST(UNetTest, OldCheckpointConfigsReadWithoutTheCvPrior) {
  const auto config = ReadOptions<OccupancyTrainConfig>(ConfigNode::FromString(
      "model: {unet: {base_channels: 8, levels: 2, input_skip: true, prior: 0.01}}"));
  EXPECT_FALSE(config.model.unet.cv_prior);
  OccupancyModelConfig m = SmallModel();
  EXPECT_EQ(UNetInputChannels(m.raster, m.unet, m.num_slices), 28);
  m.unet.cv_prior = true;
  EXPECT_EQ(UNetInputChannels(m.raster, m.unet, m.num_slices), 28 + m.num_slices);
  // The p_cv planes must be part of the input.
  EXPECT_THROW(UNet(m.num_slices, m.num_slices, m.unet), std::invalid_argument);
}

// An untrained cv_prior network is the constant_velocity predictor: through the sample builder
// (training) and through the `unet` predictor loading a checkpoint (inference).
TEST(UNetTest, UntrainedCvPriorUNetReproducesConstantVelocity) {
  torch::set_num_threads(2);
  OccupancyTrainConfig config;
  config.model = SmallModel();
  config.model.unet.cv_prior = true;
  const OccupancyModelConfig& m = config.model;
  const std::vector<Scenario> scenarios = TrafficScenarios(1);
  const int frame = 30;
  const PlannerInput input = LogPlannerInput(scenarios[0], frame);
  ConstantVelocityPredictor cv(CvPriorOptions(m));
  std::vector<float> expected;
  cv.Predict(input, &expected);
  double mass = 0.0;
  for (float p : expected) mass += p;
  ASSERT_GT(mass, 100.0);  // three cars over ten slices

  auto clamped = [](float p) {
    return std::clamp(p, static_cast<float>(kCvPriorEps), static_cast<float>(1.0 - kCvPriorEps));
  };
  OccupancySampleBuilder builder(m);
  ASSERT_EQ(builder.input_planes(), 28 + m.num_slices);
  std::vector<float> x(builder.input_planes() * builder.cells());
  std::vector<float> label(m.num_slices * builder.cells());
  builder.Build(scenarios[0], frame, x.data(), label.data());
  UNet net(builder.input_planes(), m.num_slices, m.unet);
  net->eval();
  const torch::Tensor o =
      torch::sigmoid(
          net->forward(torch::from_blob(
              x.data(), {1, builder.input_planes(), m.raster.grid.size_y, m.raster.grid.size_x})))
          .contiguous();
  ASSERT_EQ(static_cast<size_t>(o.numel()), expected.size());
  const float* got = o.data_ptr<float>();
  for (size_t k = 0; k < expected.size(); ++k) {
    ASSERT_NEAR(got[k], clamped(expected[k]), 1e-4) << k;
  }

  const fs::path dir = fs::temp_directory_path() / "g2dp_occ_cv_prior_test";
  fs::create_directories(dir);
  std::ofstream(dir / "config.yaml") << YAML::Dump(WriteOptions(config)) << "\n";
  torch::save(net, (dir / "model.pt").string());
  OccupancyPredictorRegistry registry("occupancy predictor");
  RegisterBuiltinOccupancyPredictors(registry);
  auto unet = registry.Create("unet", ConfigNode::FromString("checkpoint: " + dir.string()));
  std::vector<float> occ;
  unet->Predict(input, &occ);
  ASSERT_EQ(occ.size(), expected.size());
  for (size_t k = 0; k < expected.size(); ++k) {
    ASSERT_NEAR(occ[k], clamped(expected[k]), 1e-4) << k;
  }
  fs::remove_all(dir);
}

// Training starts at the prior's loss and a few steps only improve on it.
TEST(UNetTest, CvPriorTrainingImprovesOnThePrior) {
  OccupancyTrainConfig config;
  config.model = SmallModel();
  config.model.unet.cv_prior = true;
  config.model.raster.grid.size_x = 32;
  config.model.raster.grid.size_y = 24;
  config.model.raster.grid.origin_y = -12.0;
  config.train.output = (fs::temp_directory_path() / "g2dp_occ_cv_train_test").string();
  fs::remove_all(config.train.output);
  config.train.epochs = 1;
  config.train.steps_per_epoch = 10;
  config.train.batch_size = 2;
  config.train.frame_stride = 100;
  config.train.log_every = 2;
  config.train.learning_rate = 1e-2;
  config.train.max_val_samples = 4;
  const std::vector<Scenario> train = TrafficScenarios(2);
  std::ostringstream log;
  const OccupancyTrainResult r = TrainOccupancyUNet(config, train, train, log);
  EXPECT_EQ(r.steps, 10);
  EXPECT_LT(r.last_train_loss, r.first_train_loss) << log.str();
  EXPECT_LT(r.last_val_loss, r.first_train_loss) << log.str();
  fs::remove_all(config.train.output);
}

// A `unet` predictor's deferred prediction, computed block by block in any order, equals its full
// prediction bit for bit, and stays valid after the predictor's next predictions; a cost volume
// built with `deferred` equals one built at once, cell for cell, after computing only the blocks
// read. The model has the shipped checkpoint's kind (input skip, cv_prior), random weights and a
// grid that 16-cell blocks do not tile.
TEST(UNetTest, DeferredPredictionEqualsTheFullOneBitForBit) {
  if (!UNetTail::Supported(28 + 10)) GTEST_SKIP() << "no AVX2/FMA: no deferred prediction";
  OccupancyTrainConfig config;
  config.model = SmallModel();  // 48 x 40 cells, 10 slices
  config.model.unet.cv_prior = true;
  config.model.unet.input_skip = true;
  const OccupancyModelConfig& m = config.model;
  UNet net(UNetInputChannels(m.raster, m.unet, m.num_slices), m.num_slices, m.unet);
  {
    torch::NoGradGuard no_grad;
    torch::manual_seed(8);
    for (auto& p : net->parameters()) p.copy_(torch::randn_like(p) * 0.1);
  }
  const fs::path dir = fs::temp_directory_path() / "g2dp_occ_deferred_test";
  fs::create_directories(dir);
  std::ofstream(dir / "config.yaml") << YAML::Dump(WriteOptions(config)) << "\n";
  torch::save(net, (dir / "model.pt").string());
  OccupancyPredictorRegistry registry("occupancy predictor");
  RegisterBuiltinOccupancyPredictors(registry);
  const ConfigNode node = ConfigNode::FromString("checkpoint: " + dir.string());
  auto unet = registry.Create("unet", node);
  const std::vector<Scenario> scenarios = TrafficScenarios(1);
  const PlannerInput input = LogPlannerInput(scenarios[0], 30);
  const PlannerInput later = LogPlannerInput(scenarios[0], 40);

  std::vector<float> full, other;
  unet->Predict(input, &full);
  std::unique_ptr<DeferredOccupancy> deferred = unet->PredictDeferred(input);
  ASSERT_NE(deferred, nullptr);
  unet->Predict(later, &other);  // the next frames' predictions leave it as it was
  std::unique_ptr<DeferredOccupancy> next = unet->PredictDeferred(later);
  const GridSpec& g = unet->grid();
  std::vector<CellBlock> blocks;
  for (int tau = 1; tau <= m.num_slices; tau += 8) {
    for (int j = 0; j < g.size_y; j += 16) {
      for (int i = 0; i < g.size_x; i += 16) {
        blocks.push_back({tau, std::min(tau + 8, m.num_slices + 1), i, std::min(i + 16, g.size_x),
                          j, std::min(j + 16, g.size_y)});
      }
    }
  }
  std::mt19937 rng(2);
  std::shuffle(blocks.begin(), blocks.end(), rng);
  std::vector<float> pieces(full.size(), -1.0f);
  for (const CellBlock& b : blocks) deferred->Compute(b, pieces.data());
  ASSERT_EQ(std::memcmp(pieces.data(), full.data(), full.size() * sizeof(float)), 0);
  std::vector<float> next_pieces(full.size(), -1.0f);
  for (const CellBlock& b : blocks) next->Compute(b, next_pieces.data());
  ASSERT_EQ(std::memcmp(next_pieces.data(), other.data(), other.size() * sizeof(float)), 0);

  // Through the cost-volume builder: deferred against at once.
  auto unet_deferred = registry.Create("unet", node);
  CostVolumeOptions at_once;
  at_once.deferred = false;
  CostVolumeBuilder eager(unet.get(), at_once);
  CostVolumeBuilder lazy(unet_deferred.get(), CostVolumeOptions{});
  const auto a = eager.Build(input);
  const auto b = lazy.Build(input);
  EXPECT_FALSE(a->deferred());
  ASSERT_TRUE(b->deferred());
  const CostSample qa = a->Query(3.0, 2.0, 1.0), qb = b->Query(3.0, 2.0, 1.0);
  EXPECT_EQ(qa.value, qb.value);
  EXPECT_EQ(qa.d_dx, qb.d_dx);
  EXPECT_EQ(b->computed_blocks(), 1);
  for (int tau = 1; tau <= m.num_slices; ++tau) {
    ASSERT_EQ(std::memcmp(a->slice(tau), b->slice(tau), g.cells() * sizeof(float)), 0) << tau;
  }
  EXPECT_EQ(b->computed_blocks(), 18);  // 3 x 3 blocks (the last partial) x 2 slice groups
  EXPECT_EQ(lazy.last_occupancy(), eager.last_occupancy());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace g2dp
