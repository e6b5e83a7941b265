#include "engine/mdp.h"

#include <gtest/gtest.h>

#include "tests/engine/test_mdps.h"

namespace apprentice::engine {
namespace {

TEST(TransitionsBuilder, SumsDuplicatesAndListsSuccessorsOnce) {
  TransitionsBuilder b(3, 2);
  b.Add(0, 0, 1, 0.25);
  b.Add(0, 0, 1, 0.25);
  b.Add(0, 0, 2, 0.5);
  b.Add(0, 1, 0, 1.0);
  for (int s = 1; s < 3; ++s)
    for (int a = 0; a < 2; ++a) b.Add(s, a, s, 1.0);
  Result<Transitions> t = std::move(b).Build();
  ASSERT_TRUE(t.ok()) << t.error().message;
  ASSERT_EQ(t->Successors(0).size(), 3u);
  EXPECT_EQ(t->Successors(0)[0], 1);
  EXPECT_EQ(t->Successors(0)[1], 2);
  EXPECT_EQ(t->Successors(0)[2], 0);
  EXPECT_DOUBLE_EQ(t->Probability(0, 0, 0), 0.5);
  EXPECT_DOUBLE_EQ(t->Probability(0, 0, 1), 0.5);
  EXPECT_DOUBLE_EQ(t->Probability(0, 0, 2), 0.0);
  EXPECT_DOUBLE_EQ(t->Probability(0, 1, 2), 1.0);
  EXPECT_EQ(t->NonZeros(), 3 + 4);
  // states 1 and 2 have the same block (a self-loop for both actions): stored once
  EXPECT_EQ(t->NumBlocks(), 2);
}

TEST(TransitionsBuilder, RejectsRowsThatDoNotSumToOne) {
  TransitionsBuilder b(2, 1);
  b.Add(0, 0, 1, 0.7);
  b.Add(1, 0, 1, 1.0);
  Result<Transitions> t = std::move(b).Build();
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("state 0, action 0"), std::string::npos) << t.error().message;
}

TEST(TransitionsBuilder, RejectsEmptyRowsNegativeNaNAndOutOfRange) {
  {
    TransitionsBuilder b(2, 1);
    b.Add(0, 0, 0, 1.0);  // state 1 has no successor
    EXPECT_FALSE(std::move(b).Build().ok());
  }
  {
    TransitionsBuilder b(1, 1);
    b.Add(0, 0, 0, -0.5);
    EXPECT_FALSE(std::move(b).Build().ok());
  }
  {
    TransitionsBuilder b(1, 1);
    b.Add(0, 0, 0, std::nan(""));
    EXPECT_FALSE(std::move(b).Build().ok());
  }
  {
    TransitionsBuilder b(1, 1);
    b.Add(0, 0, 5, 1.0);
    Result<Transitions> t = std::move(b).Build();
    ASSERT_FALSE(t.ok());
    EXPECT_NE(t.error().message.find("out of range"), std::string::npos);
  }
}

TEST(TabularMdp, ValidateNamesTheProblem) {
  TabularMdp mdp = testing::RandomMdp(5, 2, 2, 3, 0.9, 1);
  EXPECT_TRUE(mdp.Validate().ok());
  TabularMdp bad = mdp;
  bad.initial[0] += 0.5;
  EXPECT_FALSE(bad.Validate().ok());
  bad = mdp;
  bad.state_features.coeffRef(0, 0) = std::nan("");
  EXPECT_FALSE(bad.Validate().ok());
  bad = mdp;
  bad.feature_names = {"only one"};
  EXPECT_FALSE(bad.Validate().ok());
  bad = mdp;
  bad.terminal = {1};
  EXPECT_FALSE(bad.Validate().ok());
}

TEST(LinearReward, IsFeaturesTimesWeights) {
  TabularMdp mdp = testing::RandomMdp(6, 2, 2, 3, 0.9, 2);
  Eigen::VectorXd w(3);
  w << 1.0, -2.0, 0.5;
  Reward r = LinearReward(mdp, w);
  for (int s = 0; s < 6; ++s)
    EXPECT_NEAR(r.state[s], Eigen::MatrixXd(mdp.state_features).row(s).dot(w), 1e-15);
  EXPECT_EQ(r.state_action.size(), 0);
}

}  // namespace
}  // namespace apprentice::engine
