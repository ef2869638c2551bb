// profile_operators (agents/nn/operator_profile.h) on work whose operators are known.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <map>

#include "agents/nn/operator_profile.h"

namespace skipframe {
namespace {

TEST(OperatorProfile, CountsEachOperatorsCallsAndSortsBySelfTime) {
  const torch::Tensor a = torch::rand({256, 256});
  const torch::Tensor b = torch::rand({256, 256});
  const auto operators = profile_operators([&] {
    for (int i = 0; i < 3; ++i) (void)torch::mm(a, b);
    for (int i = 0; i < 5; ++i) (void)(a + b);
  });
  std::map<std::string, OperatorTime> by_name;
  for (const OperatorTime& op : operators) by_name[op.name] = op;
  ASSERT_EQ(by_name.count("aten::mm"), 1u);
  ASSERT_EQ(by_name.count("aten::add"), 1u);
  EXPECT_EQ(by_name["aten::mm"].calls, 3);
  EXPECT_EQ(by_name["aten::add"].calls, 5);
  for (std::size_t i = 1; i < operators.size(); ++i) EXPECT_GE(operators[i - 1].self_ms, operators[i].self_ms);
  for (const OperatorTime& op : operators) {
    EXPECT_GE(op.self_ms, 0.0) << op.name;
    EXPECT_LE(op.self_ms, op.total_ms + 1e-9) << op.name << ": a callee's time is not the caller's own";
  }
}

TEST(OperatorProfile, SplitsCallsByInputShapesWhenAsked) {
  const torch::Tensor small = torch::rand({8, 8});
  const torch::Tensor large = torch::rand({64, 64});
  const auto operators = profile_operators([&] {
    (void)torch::mm(small, small);
    (void)torch::mm(large, large);
    (void)torch::mm(large, large);
  }, /*by_input_shapes=*/true);
  std::map<std::string, std::int64_t> mm_calls;
  for (const OperatorTime& op : operators) {
    if (op.name == "aten::mm") mm_calls[op.input_shapes] = op.calls;
  }
  ASSERT_EQ(mm_calls.size(), 2u);
  EXPECT_EQ(mm_calls["[8, 8], [8, 8]"], 1);
  EXPECT_EQ(mm_calls["[64, 64], [64, 64]"], 2);
}

TEST(OperatorProfile, StopsProfilingWhenTheWorkThrows) {
  EXPECT_THROW(profile_operators([] { throw std::runtime_error("work failed"); }), std::runtime_error);
  // The profiler was switched off: a second profile starts cleanly and sees only its own work.
  const auto operators = profile_operators([] { (void)torch::ones({4}); });
  for (const OperatorTime& op : operators) EXPECT_NE(op.name, "aten::mm");
  EXPECT_FALSE(operators.empty());
}

}  // namespace
}  // namespace skipframe
