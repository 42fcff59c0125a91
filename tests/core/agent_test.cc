// Agents, the ego vehicle footprint and scenario helpers.
#include "core/agent.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "core/scenario.h"

namespace g2dp {
namespace {

TEST(AgentTest, SpeedValidityAndBox) {
  Agent agent;
  agent.id = 3;
  agent.length = 4.0;
  agent.width = 2.0;
  agent.states.resize(3);
  agent.states[1] = AgentState{5.0, 6.0, 0.5, 3.0, -4.0, true};
  EXPECT_DOUBLE_EQ(agent.states[1].speed(), 5.0);
  EXPECT_FALSE(agent.ValidAt(0));
  EXPECT_TRUE(agent.ValidAt(1));
  EXPECT_FALSE(agent.ValidAt(3));
  EXPECT_FALSE(agent.ValidAt(-1));
  const OrientedBox box = agent.BoxAt(1);
  EXPECT_TRUE(box.center.isApprox(Vec2(5, 6)));
  EXPECT_DOUBLE_EQ(box.heading, 0.5);
  EXPECT_DOUBLE_EQ(box.length, 4.0);
  EXPECT_DOUBLE_EQ(box.width, 2.0);
}

TEST(AgentTest, TypeStrings) {
  for (AgentType t : {AgentType::kVehicle, AgentType::kPedestrian, AgentType::kBicycle,
                      AgentType::kStaticObject}) {
    EXPECT_EQ(StringToAgentType(AgentTypeToString(t)), t);
  }
  EXPECT_STREQ(AgentTypeToString(AgentType::kStaticObject), "static_object");
  EXPECT_THROW(StringToAgentType("truck"), std::invalid_argument);
  try {
    StringToAgentType("pedestrain");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'pedestrain'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("did you mean 'pedestrian'"), std::string::npos);
  }
  EXPECT_TRUE(IsVulnerable(AgentType::kBicycle));
  EXPECT_FALSE(IsVulnerable(AgentType::kVehicle));
}

TEST(VehicleParametersTest, PacificaFootprint) {
  const VehicleParameters v;
  EXPECT_NEAR(v.length(), 5.176, 1e-12);
  EXPECT_NEAR(v.rear_axle_to_center(), 1.461, 1e-12);
  const OrientedBox box = v.BoxAt({2.0, 3.0, kPi / 2.0});
  EXPECT_NEAR(box.center.x(), 2.0, 1e-12);
  EXPECT_NEAR(box.center.y(), 3.0 + 1.461, 1e-12);
  EXPECT_DOUBLE_EQ(box.length, 5.176);
  EXPECT_DOUBLE_EQ(box.width, 2.297);
  const auto corners = box.Corners();
  EXPECT_NEAR(corners[0].y(), 3.0 + v.front_length, 1e-12);  // front bumper
  EXPECT_NEAR(corners[1].y(), 3.0 - v.rear_length, 1e-12);   // rear bumper
  EXPECT_NEAR(corners[0].x(), 2.0 - v.width / 2.0, 1e-12);   // left side when facing +y
}

TEST(EgoStateTest, Speed) {
  EgoState ego;
  ego.vx = 6.0;
  ego.vy = 8.0;
  EXPECT_DOUBLE_EQ(ego.speed(), 10.0);
}

TEST(ScenarioTest, TagsAgentsAndTime) {
  Scenario s;
  s.tags = {"imperfect_expert", "night"};
  Agent a;
  a.id = 11;
  Agent b;
  b.id = 12;
  s.agents = {a, b};
  s.history_frames = 20;
  s.num_frames = 171;
  EXPECT_TRUE(s.HasTag("night"));
  EXPECT_FALSE(s.HasTag("nigh"));
  ASSERT_NE(s.FindAgent(12), nullptr);
  EXPECT_EQ(s.FindAgent(12)->id, 12);
  EXPECT_EQ(s.FindAgent(13), nullptr);
  EXPECT_DOUBLE_EQ(s.TimeOf(20), 0.0);
  EXPECT_NEAR(s.TimeOf(0), -2.0, 1e-12);
  EXPECT_NEAR(s.duration(), 15.0, 1e-12);
}

}  // namespace
}  // namespace g2dp
