// randomize_limited_and_rotational_joints against dm_control's suite/utils/randomizers.py, on a
// model with one joint of every kind, so each branch's draws and their order are pinned down.
#include "envs/randomizers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

namespace skipframe {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Joints in id order: free, limited hinge, unlimited hinge, limited slide, unlimited slide,
// limited ball (60 degrees), unlimited ball. Distinct axes keep the inertia matrix regular.
const char* kEveryJointKind = R"(
<mujoco>
  <worldbody>
    <body name="free" pos="1 2 3"><freejoint name="free"/><geom size="0.1"/></body>
    <body name="hinges" pos="0 0 1">
      <joint name="limited_hinge" type="hinge" axis="1 0 0" limited="true" range="-30 45"/>
      <joint name="hinge" type="hinge" axis="0 1 0" limited="false"/>
      <joint name="limited_slide" type="slide" axis="1 0 0" limited="true" range="-0.5 0.25"/>
      <joint name="slide" type="slide" axis="0 0 1" limited="false"/>
      <geom size="0.1"/>
      <body name="limited_ball" pos="0 0 1">
        <joint name="limited_ball" type="ball" limited="true" range="0 60"/>
        <geom size="0.1"/>
        <body name="ball" pos="0 0 1">
          <joint name="ball" type="ball" limited="false"/>
          <geom size="0.1"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
)";

class Randomizers : public ::testing::Test {
 protected:
  void SetUp() override {
    // One file per test and process: ctest may run the tests in parallel.
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    path_ = std::filesystem::temp_directory_path() /
            ("randomizers_test_" + test + "_" + std::to_string(::getpid()) + ".xml");
    std::ofstream(path_) << kEveryJointKind;
  }
  void TearDown() override { std::filesystem::remove(path_); }
  std::filesystem::path path_;
};

double norm(const double* v, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += v[i] * v[i];
  return std::sqrt(s);
}

TEST_F(Randomizers, EveryJointKindDrawsInJointOrderAsDmControlDoes) {
  Physics physics(path_.string());
  const mjModel* m = physics.model();
  for (std::uint32_t seed : {0u, 1u, 42u}) {
    SCOPED_TRACE(seed);
    physics.reset();
    RandomState random(seed);
    randomize_limited_and_rotational_joints(physics, random);
    const double* qpos = physics.data()->qpos;
    RandomState expected(seed);

    // free: position untouched, quaternion = normalised rand(4).
    const double* free = qpos + m->jnt_qposadr[physics.joint_id("free")];
    EXPECT_EQ(free[0], 1.0);
    EXPECT_EQ(free[1], 2.0);
    EXPECT_EQ(free[2], 3.0);
    double quat[4];
    for (double& q : quat) q = expected.random_sample();
    const double quat_norm = norm(quat, 4);
    for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(free[3 + i], quat[i] / quat_norm);

    const int limited_hinge = physics.joint_id("limited_hinge");
    EXPECT_EQ(qpos[m->jnt_qposadr[limited_hinge]],
              expected.uniform(m->jnt_range[2 * limited_hinge], m->jnt_range[2 * limited_hinge + 1]));
    EXPECT_EQ(qpos[m->jnt_qposadr[physics.joint_id("hinge")]], expected.uniform(-kPi, kPi));
    const int limited_slide = physics.joint_id("limited_slide");
    EXPECT_EQ(qpos[m->jnt_qposadr[limited_slide]], expected.uniform(-0.5, 0.25));
    EXPECT_EQ(qpos[m->jnt_qposadr[physics.joint_id("slide")]], 0.0);  // unlimited slide: untouched

    // limited ball: a rotation by random_sample() * 60 degrees about a normalised randn(3) axis.
    const double* limited_ball = qpos + m->jnt_qposadr[physics.joint_id("limited_ball")];
    double axis[3];
    for (double& a : axis) a = expected.randn();
    const double axis_norm = norm(axis, 3);
    const double angle = expected.random_sample() * (60.0 * kPi / 180.0);
    EXPECT_NEAR(limited_ball[0], std::cos(angle / 2.0), 1e-15);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(limited_ball[1 + i], axis[i] / axis_norm * std::sin(angle / 2.0), 1e-15);

    // unlimited ball: normalised randn(4) (the first value is the Gaussian cached by randn(3)).
    const double* ball = qpos + m->jnt_qposadr[physics.joint_id("ball")];
    for (double& q : quat) q = expected.randn();
    const double ball_norm = norm(quat, 4);
    for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(ball[i], quat[i] / ball_norm);

    EXPECT_EQ(random.serialize(), expected.serialize());  // nothing else was drawn
  }
}

TEST_F(Randomizers, LimitedDrawsStayInsideTheirRanges) {
  Physics physics(path_.string());
  const mjModel* m = physics.model();
  RandomState random(7);
  for (int episode = 0; episode < 200; ++episode) {
    physics.reset();
    randomize_limited_and_rotational_joints(physics, random);
    const double* qpos = physics.data()->qpos;
    for (const char* name : {"limited_hinge", "limited_slide"}) {
      const int joint = physics.joint_id(name);
      EXPECT_GE(qpos[m->jnt_qposadr[joint]], m->jnt_range[2 * joint]) << name;
      EXPECT_LT(qpos[m->jnt_qposadr[joint]], m->jnt_range[2 * joint + 1]) << name;
    }
    const double hinge = qpos[m->jnt_qposadr[physics.joint_id("hinge")]];
    EXPECT_GE(hinge, -kPi);
    EXPECT_LT(hinge, kPi);
    // The limited ball turns by at most 60 degrees: cos(angle / 2) >= cos(30 degrees).
    EXPECT_GE(qpos[m->jnt_qposadr[physics.joint_id("limited_ball")]], std::cos(kPi / 6.0) - 1e-12);
    EXPECT_NEAR(norm(qpos + m->jnt_qposadr[physics.joint_id("ball")], 4), 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace skipframe
