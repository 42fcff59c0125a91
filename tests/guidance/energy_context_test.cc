// The per-call energy context: constant-velocity and oracle futures in the ego frame, the nearest
// neighbours, the map crop and the speed limit.
#include "guidance/energy_context.h"

#include <gtest/gtest.h>

#include "core/scenario.h"

namespace g2dp {
namespace {

ObservedAgent Observed(int id, double x, double y, double heading, double vx, double vy) {
  ObservedAgent agent;
  agent.id = id;
  agent.length = 4.0;
  agent.width = 2.0;
  AgentState s;
  s.x = x;
  s.y = y;
  s.heading = heading;
  s.vx = vx;
  s.vy = vy;
  s.valid = true;
  agent.history.push_back(s);
  return agent;
}

TEST(EnergyContextTest, ConstantVelocityFuturesInTheEgoFrame) {
  const Pose2 ego{100.0, 50.0, kPi / 2};  // facing +y globally
  const auto futures =
      ConstantVelocityFutures({Observed(7, 100.0, 60.0, kPi / 2, 0.0, 5.0)}, ego, 30, 0.1);
  ASSERT_EQ(futures.size(), 1u);
  ASSERT_EQ(futures[0].boxes.size(), 31u);
  // 10 m ahead of the ego, driving ahead at 5 m/s: x = 10 + 5 t, y = 0, heading 0 (ego frame).
  EXPECT_NEAR(futures[0].boxes[0].center.x(), 10.0, 1e-9);
  EXPECT_NEAR(futures[0].boxes[20].center.x(), 20.0, 1e-9);
  EXPECT_NEAR(futures[0].boxes[20].center.y(), 0.0, 1e-9);
  EXPECT_NEAR(futures[0].boxes[20].heading, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(futures[0].boxes[20].length, 4.0);
}

TEST(EnergyContextTest, NearestNeighboursOracleFuturesMapAndSpeedLimit) {
  Scenario scenario;
  scenario.dt = 0.1;
  scenario.history_frames = 0;
  scenario.num_frames = 40;
  for (int id : {1, 2, 3}) {
    Agent agent;
    agent.id = id;
    agent.length = 4.0;
    agent.width = 2.0;
    agent.states.resize(40);
    for (int f = 0; f < 40; ++f) {
      AgentState& s = agent.states[f];
      s.x = 10.0 * id + 0.3 * f;  // 3 m/s along +x
      s.y = 0.0;
      s.valid = f < 25;  // the log ends at frame 24
    }
    scenario.agents.push_back(agent);
  }
  Lane lane;
  lane.id = 4;
  lane.centerline = Polyline({Vec2(-20, 0), Vec2(200, 0)});
  lane.left_boundary = {Vec2(-20, 2), Vec2(200, 2)};
  lane.right_boundary = {Vec2(-20, -2), Vec2(200, -2)};
  lane.speed_limit = 13.0;
  scenario.map.lanes.push_back(lane);
  scenario.map.drivable_area.push_back({Vec2(-20, -2), Vec2(200, -2), Vec2(200, 2), Vec2(-20, 2)});
  scenario.map.drivable_area.push_back({Vec2(500, 500), Vec2(510, 500), Vec2(510, 510)});
  scenario.map.BuildIndex();
  scenario.route.lane_ids = {4};

  PlannerInput input;
  input.frame = 5;
  input.ego.pose = Pose2{0.0, 0.0, 0.0};
  for (const Agent& a : scenario.agents) {
    input.agents.push_back(Observed(a.id, a.states[5].x, 0.0, 0.0, 3.0, 0.0));
  }
  input.map = &scenario.map;
  input.route = &scenario.route;
  input.scenario = &scenario;
  EnergyContextOptions options;
  options.max_neighbours = 2;
  const EnergyContext ctx = MakeEnergyContext(input, nullptr, 30, 0.1, options);

  ASSERT_EQ(ctx.predicted_futures->size(), 2u);  // the two nearest: ids 1 and 2
  EXPECT_EQ((*ctx.predicted_futures)[0].id, 1);
  EXPECT_EQ((*ctx.predicted_futures)[1].id, 2);
  ASSERT_EQ(ctx.oracle_futures->size(), 2u);
  const NeighbourFuture& oracle = (*ctx.oracle_futures)[0];
  EXPECT_NEAR(oracle.boxes[10].center.x(), 10.0 + 0.3 * 15, 1e-9);
  EXPECT_TRUE(oracle.valid[19]);   // frame 24
  EXPECT_FALSE(oracle.valid[20]);  // frame 25: the log has ended
  EXPECT_DOUBLE_EQ(ctx.speed_limit, 13.0);
  ASSERT_NE(ctx.map, nullptr);
  EXPECT_EQ(ctx.map->drivable_area.size(), 1u);  // the far polygon is cropped
  EXPECT_FALSE(ctx.map->route_centerline.empty());

  input.scenario = nullptr;  // honest planners: no oracle futures
  EXPECT_TRUE(MakeEnergyContext(input, nullptr, 30, 0.1).oracle_futures->empty());
}

}  // namespace
}  // namespace g2dp
