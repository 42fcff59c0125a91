#include "diffusion/denoiser_net.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "diffusion/features.h"
#include "diffusion/network_denoiser.h"

namespace g2dp {
namespace {

// A hand-built scene: ego at (100, 50) heading pi/2, one vehicle 30 m ahead with history, one
// pedestrian, one static object, one straight lane along the ego's heading (on the route).
struct Scene {
  Map map;
  Route route;
  PlannerInput input;
  Scene() {
    Lane lane;
    lane.id = 7;
    lane.centerline = Polyline({Vec2(100, 0), Vec2(100, 200)});
    lane.width = 3.6;
    lane.speed_limit = 15.0;
    map.lanes.push_back(lane);
    map.BuildIndex();
    route.lane_ids = {7};
    input.ego.pose = Pose2{100, 50, kPi / 2};
    input.ego.vx = 8.0;
    input.ego.ax = 1.0;
    input.map = &map;
    input.route = &route;
    ObservedAgent car;
    car.id = 1;
    car.length = 4.0;
    car.width = 2.0;
    for (int k = 0; k < 21; ++k) {
      AgentState s;
      s.x = 100.0;
      s.y = 80.0 - 0.5 * (20 - k);
      s.heading = kPi / 2;
      s.vy = 5.0;
      s.valid = k >= 5;  // unobserved before
      car.history.push_back(s);
    }
    ObservedAgent ped = car;
    ped.id = 2;
    ped.type = AgentType::kPedestrian;
    for (AgentState& s : ped.history) s.x = 90.0;
    ObservedAgent cone = car;
    cone.id = 3;
    cone.type = AgentType::kStaticObject;
    for (AgentState& s : cone.history) s.x = 104.0, s.y = 60.0, s.valid = true;
    input.agents = {car, ped, cone};
  }
};

// One entry of a tensor as float.
template <typename... I>
float V(const torch::Tensor& t, I... index) {
  return t.index({static_cast<int64_t>(index)...}).template item<float>();
}

TEST(FeatureBuilderTest, EgoCentricNormalisedKnownValues) {
  Scene scene;
  FeatureOptions options;
  options.ego_dynamics = true;
  FeatureBuilder builder(options);
  const SceneFeatures& f = builder.Build(scene.input);
  ASSERT_EQ(f.neighbours.sizes(), (std::vector<int64_t>{1, 32, 21, 11}));
  // The car (30 m ahead) is nearest after the pedestrian? No: the pedestrian is at distance
  // sqrt(30^2 + 10^2) > 30, so the car is agent 0. Ego-centric: x = 30, y = 0, heading 0.
  EXPECT_NEAR(V(f.neighbours, 0, 0, 20, 0), (30.0 - 10.0) / 20.0, 1e-5);
  EXPECT_NEAR(V(f.neighbours, 0, 0, 20, 1), 0.0, 1e-5);
  EXPECT_NEAR(V(f.neighbours, 0, 0, 20, 2), 1.0, 1e-6);
  EXPECT_NEAR(V(f.neighbours, 0, 0, 20, 3), 0.0, 1e-6);
  EXPECT_NEAR(V(f.neighbours, 0, 0, 20, 4), 0.5, 1e-5);  // 5 m/s forward / 10
  EXPECT_NEAR(V(f.neighbours, 0, 0, 20, 5), 0.0, 1e-5);
  EXPECT_EQ(V(f.neighbours, 0, 0, 20, 8), 1.0f);  // vehicle
  for (int c = 0; c < 11; ++c)
    EXPECT_EQ(V(f.neighbours, 0, 0, 0, c), 0.0f);  // unobserved frame stays zero
  // Pedestrian: 10 m to the ego's left (x = 30, y = +10).
  EXPECT_NEAR(V(f.neighbours, 0, 1, 20, 1), 10.0 / 20.0, 1e-5);
  EXPECT_EQ(V(f.neighbours, 0, 1, 20, 9), 1.0f);
  for (int c = 0; c < 11; ++c) EXPECT_EQ(V(f.neighbours, 0, 2, 20, c), 0.0f);  // padded agent
  // Static object: 10 m ahead, 4 m to the right.
  EXPECT_NEAR(V(f.statics, 0, 0, 0), 0.0, 1e-5);
  EXPECT_NEAR(V(f.statics, 0, 0, 1), -4.0 / 20.0, 1e-5);
  EXPECT_EQ(V(f.statics, 0, 0, 9), 1.0f);
  // Lane: slice [30, 110] m of the centreline, i.e. local x from -20 to 60 along y = 0.
  EXPECT_NEAR(V(f.lanes, 0, 0, 0, 0), (-20.0 - 10.0) / 20.0, 1e-5);
  EXPECT_NEAR(V(f.lanes, 0, 0, 19, 0), (60.0 - 10.0) / 20.0, 1e-5);
  EXPECT_NEAR(V(f.lanes, 0, 0, 0, 2), (80.0 / 19.0) / 20.0, 1e-5);  // dx to the next point
  EXPECT_NEAR(V(f.lanes, 0, 0, 0, 5), 1.8 / 20.0, 1e-5);            // left boundary offset y
  EXPECT_EQ(V(f.lanes, 0, 0, 0, 11), 1.0f);                         // no light: unknown
  EXPECT_NEAR(V(f.lane_speed, 0, 0, 0), 15.0 / 20.0, 1e-6);
  EXPECT_EQ(f.lanes[0][1].abs().sum().item<float>(), 0.0f);  // only one lane
  EXPECT_NEAR(V(f.route_lanes, 0, 0, 0, 0), -1.5, 1e-5);
  EXPECT_EQ(V(f.ego_current, 0, 0), -0.5f);
  EXPECT_EQ(V(f.ego_current, 0, 2), 1.0f);
  EXPECT_NEAR(V(f.ego_current, 0, 4), 0.8, 1e-6);
  EXPECT_NEAR(V(f.ego_current, 0, 5), 0.5, 1e-6);
}

TEST(FeatureBuilderTest, DaggerKeepsCurrentStatesOnly) {
  Scene scene;
  FeatureOptions options;
  options.neighbour_history = false;
  FeatureBuilder builder(options);
  const SceneFeatures& f = builder.Build(scene.input);
  ASSERT_EQ(f.neighbours.sizes(), (std::vector<int64_t>{1, 32, 1, 11}));
  EXPECT_NEAR(V(f.neighbours, 0, 0, 0, 0), 1.0, 1e-5);
  EXPECT_EQ(f.ego_current.size(1), 4);
}

DenoiserNetOptions SmallNet() {
  DenoiserNetOptions options;
  options.hidden(32).heads(2).encoder_layers(1).decoder_layers(1);
  return options;
}

// Random (non-zero) weights everywhere, so outputs depend on all inputs.
void Randomise(DenoiserNet& net, int seed) {
  torch::manual_seed(seed);
  torch::NoGradGuard no_grad;
  for (torch::Tensor& p : net->parameters()) p.normal_(0.0, 0.2);
}

TEST(DenoiserNetTest, ShapesPoseZeroAndCachedEncodingAgree) {
  Scene scene;
  DenoiserNet net(SmallNet());
  Randomise(net, 1);
  FeatureBuilder builder(net->options().features());
  const SceneFeatures f = builder.Build(scene.input).Clone();
  torch::manual_seed(2);
  const torch::Tensor x = torch::randn({3, 31, 4});
  const torch::Tensor t = torch::full({3}, 0.3);
  torch::NoGradGuard no_grad;
  const torch::Tensor direct = net->forward(x, t, SceneFeatures::Stack({f, f, f}));
  NetworkDenoiser denoiser(net);
  denoiser.Condition(f);
  const torch::Tensor cached = denoiser.PredictX0(x, 0.3);  // scene batch 1, broadcast
  ASSERT_EQ(cached.sizes(), x.sizes());
  EXPECT_TRUE(torch::allclose(direct, cached, 1e-5, 1e-5));
  EXPECT_TRUE(torch::equal(cached.slice(1, 0, 1), x.slice(1, 0, 1)));
  // Sample rows are independent: sample 1 alone gives the same x0.
  EXPECT_TRUE(torch::allclose(denoiser.PredictX0(x.slice(0, 1, 2), 0.3), cached.slice(0, 1, 2),
                              1e-5, 1e-5));
  // The output depends on t and on the scene.
  EXPECT_FALSE(torch::allclose(denoiser.PredictX0(x, 0.7), cached));
}

TEST(DenoiserNetTest, NeighbourOrderDoesNotMatterAndPaddingIsMasked) {
  Scene scene;
  DenoiserNet net(SmallNet());
  Randomise(net, 3);
  FeatureBuilder builder(net->options().features());
  SceneFeatures f = builder.Build(scene.input).Clone();
  const torch::Tensor x = torch::randn({2, 31, 4});
  const torch::Tensor t = torch::full({2}, 0.5);
  torch::NoGradGuard no_grad;
  const torch::Tensor base = net->forward(x, t, f);
  SceneFeatures swapped = f.Clone();
  swapped.neighbours.select(1, 0).copy_(f.neighbours.select(1, 1));
  swapped.neighbours.select(1, 1).copy_(f.neighbours.select(1, 0));
  EXPECT_TRUE(torch::allclose(net->forward(x, t, swapped), base, 1e-4, 1e-5));
  // Moving a real agent changes the plan.
  SceneFeatures moved = f.Clone();
  moved.neighbours[0][0][20][1] += 0.2;
  EXPECT_FALSE(torch::allclose(net->forward(x, t, moved), base, 1e-4, 1e-5));
}

// The encoder drops the slots after the last valid one of the batch. A scene batched with a
// fuller one keeps padded slots that it alone would drop: equal outputs show that dropping them
// is exact. A scene with no agent, static object or route lane at all still encodes.
TEST(DenoiserNetTest, DroppingTrailingPaddingIsExact) {
  Scene scene;
  DenoiserNet net(SmallNet());
  Randomise(net, 4);
  FeatureBuilder builder(net->options().features());
  const SceneFeatures sparse = builder.Build(scene.input).Clone();  // 2 agents, 1 static, 1 lane
  Scene dense_scene;
  for (int i = 0; i < 6; ++i) {  // a fuller scene: 8 agents, 5 lanes
    ObservedAgent car = dense_scene.input.agents[0];
    car.id = 10 + i;
    for (AgentState& s : car.history) s.x = 96.0 + 1.5 * i;
    dense_scene.input.agents.push_back(car);
    Lane lane = dense_scene.map.lanes[0];
    lane.id = 20 + i;
    lane.centerline = Polyline({Vec2(96.0 + 1.5 * i, 0), Vec2(96.0 + 1.5 * i, 200)});
    if (i < 4) dense_scene.map.lanes.push_back(lane);
  }
  dense_scene.map.BuildIndex();
  const SceneFeatures dense = builder.Build(dense_scene.input).Clone();
  torch::manual_seed(5);
  const torch::Tensor x = torch::randn({2, 31, 4});
  const torch::Tensor t = torch::full({2}, 0.4);
  torch::NoGradGuard no_grad;
  const torch::Tensor both = net->forward(x, t, SceneFeatures::Stack({sparse, dense}));
  EXPECT_TRUE(torch::allclose(
      both.slice(0, 0, 1), net->forward(x.slice(0, 0, 1), t.slice(0, 0, 1), sparse), 1e-5, 1e-5));
  EXPECT_TRUE(torch::allclose(both.slice(0, 1, 2),
                              net->forward(x.slice(0, 1, 2), t.slice(0, 1, 2), dense), 1e-5, 1e-5));
  EXPECT_GT(net->Encode(SceneFeatures::Stack({sparse, dense})).tokens.size(1),
            net->Encode(sparse).tokens.size(1));
  SceneFeatures empty = sparse.Clone();
  for (torch::Tensor* part :
       {&empty.neighbours, &empty.statics, &empty.lanes, &empty.lane_speed, &empty.route_lanes}) {
    part->zero_();
  }
  const EncodedScene encoded = net->Encode(empty);
  EXPECT_EQ(encoded.tokens.size(1), 1);  // the ego token only
  EXPECT_TRUE(torch::isfinite(net->forward(x, t, empty)).all().item<bool>());
}

TEST(DenoiserNetTest, CheckpointRoundTrip) {
  DenoiserNetOptions options = SmallNet();
  options.features().neighbour_history = false;
  DenoiserNet net(options);
  Randomise(net, 4);
  const std::string dir =
      (std::filesystem::temp_directory_path() / "g2dp_denoiser_ckpt_test").string();
  SaveDenoiserCheckpoint(net, dir);
  DenoiserNet loaded = LoadDenoiserCheckpoint(dir);
  EXPECT_FALSE(loaded->options().features().neighbour_history);
  Scene scene;
  FeatureBuilder builder(options.features());
  const SceneFeatures f = builder.Build(scene.input).Clone();
  const torch::Tensor x = torch::randn({1, 31, 4}), t = torch::full({1}, 0.2);
  torch::NoGradGuard no_grad;
  EXPECT_TRUE(torch::equal(net->forward(x, t, f), loaded->forward(x, t, f)));
  EXPECT_THROW(LoadDenoiserCheckpoint(dir + "_missing"), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(DenoiserNetTest, RejectsBadOptions) {
  DenoiserNetOptions options;
  options.hidden(30).heads(4);
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THROW(DenoiserNet{options}, std::invalid_argument);
  options.hidden(32).poses_per_token(7);
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("poses_per_token"), std::string::npos);
}

// An external model written in TorchScript: x0 = x_t * 0.5 + mean of the lanes' x channel.
TEST(TorchScriptDenoiserTest, LoadsAndFollowsTheContract) {
  torch::jit::Module module("ExternalDenoiser");
  module.define(R"(
    def forward(self, x_t, t, neighbours, statics, lanes, lane_speed, route_lanes, ego_current):
        return x_t * 0.5 + lanes[:, :, :, 0].mean() + 0.0 * t.view(-1, 1, 1)
  )");
  const std::string path =
      (std::filesystem::temp_directory_path() / "g2dp_external_denoiser.pt").string();
  module.save(path);
  TorchScriptDenoiser denoiser(path, FeatureOptions());
  Scene scene;
  FeatureBuilder builder;
  const SceneFeatures& f = builder.Build(scene.input);
  denoiser.Condition(f);
  const torch::Tensor x = torch::ones({2, 31, 4});
  const torch::Tensor out = denoiser.PredictX0(x, 0.5);
  EXPECT_NEAR(out[1][3][2].item<float>(), 0.5 + f.lanes.select(3, 0).mean().item<float>(), 1e-6);

  torch::jit::Module bad("BadDenoiser");
  bad.define(R"(
    def forward(self, x_t, t, neighbours, statics, lanes, lane_speed, route_lanes, ego_current):
        return x_t[:, 1:]
  )");
  bad.save(path);
  TorchScriptDenoiser wrong(path, FeatureOptions());
  wrong.Condition(f);
  try {
    wrong.PredictX0(x, 0.5);
    ADD_FAILURE() << "expected a shape error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  std::filesystem::remove(path);
  EXPECT_THROW(TorchScriptDenoiser(path, FeatureOptions()), std::runtime_error);
}

}  // namespace
}  // namespace g2dp
