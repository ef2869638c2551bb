// finger-spin against dm_control 1.0.7 (suite/finger.py, finger.xml): spec, model facts and site
// ids, the start (hidden sites, lowered damping, rejection-sampled joints), the sensor-based
// observation and the spin reward on constructed states.
#include <gtest/gtest.h>

#include <cmath>

#include "envs/dmc_env.h"

namespace skipframe {
namespace {

constexpr const char* kTask = "finger-spin";
constexpr double kDegree = M_PI / 180.0;

TEST(FingerSpin, SpecMatchesDmControl) {
  const auto env = make_env(kTask, EnvOptions{});
  const EnvSpec& spec = env->spec();
  EXPECT_EQ(spec.state_dim, 9);  // position 4, velocity 3, touch 2
  EXPECT_EQ(spec.action_dim, 2);
  EXPECT_EQ(spec.action_low, (std::vector<double>{-1.0, -1.0}));
  EXPECT_EQ(spec.action_high, (std::vector<double>{1.0, 1.0}));
  EXPECT_DOUBLE_EQ(spec.physics_timestep, 0.01);
  EXPECT_EQ(spec.n_sub_steps, 2);
  EXPECT_DOUBLE_EQ(spec.control_timestep, 0.02);
  EXPECT_EQ(spec.episode_steps, 1000);
  EXPECT_EQ(spec.default_action_repeat, 2);
  EXPECT_EQ(spec.camera, "cam0");
}

TEST(FingerSpin, EpisodeIsExactly1000ControlSteps) {
  const auto env = make_env(kTask, EnvOptions{});
  env->reset(0);
  const std::vector<double> zero(2, 0.0);
  for (int step = 1; step < 1000; ++step) ASSERT_FALSE(env->step(zero).last()) << "step " << step;
  const TimeStep last = env->step(zero);
  EXPECT_TRUE(last.last());
  EXPECT_EQ(last.discount, 1.0);
  EXPECT_NEAR(env->physics().time(), 20.0, 1e-9);  // time_limit 20 s
  EXPECT_ANY_THROW(env->step(zero));
}

TEST(FingerSpin, ModelFacts) {
  const auto env = make_env(kTask, EnvOptions{});
  const Physics& physics = env->physics();
  const mjModel* m = physics.model();
  EXPECT_EQ(m->opt.cone, mjCONE_ELLIPTIC);
  EXPECT_EQ(m->opt.iterations, 200);
  EXPECT_TRUE(m->opt.disableflags & mjDSBL_GRAVITY);
  // Site ids the task (and EnvPool's port) address directly.
  EXPECT_EQ(physics.site_id("target"), 0);
  EXPECT_EQ(physics.site_id("touchtop"), 1);
  EXPECT_EQ(physics.site_id("touchbottom"), 2);
  EXPECT_EQ(physics.site_id("tip"), 3);
  EXPECT_EQ(m->site_group[1], 3);  // touch sites are never drawn
  EXPECT_EQ(m->site_group[2], 3);
  EXPECT_EQ(m->site_group[0], 0);  // target and tip are drawn unless the task hides them
  EXPECT_EQ(m->site_group[3], 0);

  ASSERT_EQ(m->njnt, 3);
  const int proximal = physics.joint_id("proximal");
  const int distal = physics.joint_id("distal");
  const int hinge = physics.joint_id("hinge");
  EXPECT_EQ(proximal, 0);
  EXPECT_EQ(distal, 1);
  EXPECT_EQ(hinge, 2);
  for (const int j : {proximal, distal}) {
    EXPECT_TRUE(m->jnt_limited[j]);
    EXPECT_NEAR(m->jnt_range[2 * j], -110.0 * kDegree, 1e-12);
    EXPECT_NEAR(m->jnt_range[2 * j + 1], 110.0 * kDegree, 1e-12);
    EXPECT_DOUBLE_EQ(m->dof_damping[m->jnt_dofadr[j]], 2.5);
  }
  EXPECT_NEAR(m->qpos0[m->jnt_qposadr[proximal]], -90.0 * kDegree, 1e-12);  // ref="-90"
  EXPECT_FALSE(m->jnt_limited[hinge]);
  EXPECT_DOUBLE_EQ(m->dof_frictionloss[m->jnt_dofadr[hinge]], 0.1);
  EXPECT_DOUBLE_EQ(m->dof_damping[m->jnt_dofadr[hinge]], 0.5);  // the XML's; reset lowers it
  ASSERT_EQ(m->nu, 2);
  EXPECT_DOUBLE_EQ(m->actuator_gear[6 * 0], 30.0);
  EXPECT_DOUBLE_EQ(m->actuator_gear[6 * 1], 15.0);
  EXPECT_EQ(m->actuator_trnid[2 * 0], proximal);
  EXPECT_EQ(m->actuator_trnid[2 * 1], distal);
  // Contact parameters of every geom (the suite's class defaults).
  for (int g = 0; g < m->ngeom; ++g) {
    EXPECT_DOUBLE_EQ(m->geom_solref[mjNREF * g + 0], 0.02);
    EXPECT_DOUBLE_EQ(m->geom_solimp[mjNIMP * g + 0], 0.0);
    EXPECT_DOUBLE_EQ(m->geom_solimp[mjNIMP * g + 1], 0.9);
  }
  EXPECT_EQ(m->geom_contype[physics.geom_id("distal")], 0);  // only the fingertip collides
  EXPECT_EQ(m->nsensor, 12);
  EXPECT_EQ(physics.id(mjOBJ_CAMERA, "cam0"), 0);
}

TEST(FingerSpin, ResetHidesTargetAndTipAndLowersSpinnerDamping) {
  const auto env = make_env(kTask, EnvOptions{});
  const mjModel* m = env->physics().model();
  float tip_rgb_before[3];
  for (int c = 0; c < 3; ++c) tip_rgb_before[c] = m->site_rgba[4 * 3 + c];
  env->reset(0);
  EXPECT_EQ(m->site_rgba[4 * 0 + 3], 0.0f);  // target alpha
  EXPECT_EQ(m->site_rgba[4 * 3 + 3], 0.0f);  // tip alpha
  // Stride 4: the tip's colour channels and the touch sites are untouched (EnvPool's stride-3
  // write zeroes the tip's red channel instead).
  for (int c = 0; c < 3; ++c) EXPECT_EQ(m->site_rgba[4 * 3 + c], tip_rgb_before[c]);
  EXPECT_EQ(m->site_rgba[4 * 1 + 3], 1.0f);
  EXPECT_EQ(m->site_rgba[4 * 2 + 3], 1.0f);
  EXPECT_DOUBLE_EQ(m->dof_damping[m->jnt_dofadr[env->physics().joint_id("hinge")]], 0.03);
}

TEST(FingerSpin, HiddenSitesDoNotShowInPixels) {
  // With alpha 0 the frame equals one rendered with the two sites left out altogether (moved to
  // a group the default options do not draw); with alpha 1 they would show.
  const auto env = make_env(kTask, EnvOptions{});
  env->reset(0);
  mjModel* m = env->physics().model();
  const std::vector<std::uint8_t> as_dm_control = env->render();
  for (const int site : {0, 3}) m->site_group[site] = 5;
  EXPECT_EQ(env->render(), as_dm_control);
  for (const int site : {0, 3}) {
    m->site_group[site] = 0;
    m->site_rgba[4 * site + 3] = 1.0f;
  }
  EXPECT_NE(env->render(), as_dm_control);
}

TEST(FingerSpin, StartIsTheFirstContactFreeDrawInDmControlOrder) {
  // An independent replay of _set_random_joint_angles: (proximal, distal, hinge) triples from
  // the same seed, the first that a fresh physics finds contact-free.
  const auto env = make_env(kTask, EnvOptions{});
  Physics probe("finger.xml");
  const mjModel* pm = probe.model();
  int rejected_somewhere = 0;
  for (std::uint32_t seed = 0; seed < 200; ++seed) {
    env->reset(seed);
    const mjData* d = env->physics().data();
    EXPECT_EQ(d->ncon, 0) << "seed " << seed;
    RandomState random(seed);
    double q[3];
    int draws = 0;
    do {
      q[0] = random.uniform(pm->jnt_range[0], pm->jnt_range[1]);
      q[1] = random.uniform(pm->jnt_range[2], pm->jnt_range[3]);
      q[2] = random.uniform(-M_PI, M_PI);
      probe.reset();
      for (int j = 0; j < 3; ++j) probe.data()->qpos[j] = q[j];
      probe.forward_without_actuation();
      ++draws;
      ASSERT_LE(draws, 1000);
    } while (probe.data()->ncon > 0);
    if (draws > 1) ++rejected_somewhere;
    for (int j = 0; j < 3; ++j) EXPECT_EQ(d->qpos[j], q[j]) << "seed " << seed << " joint " << j;
    EXPECT_LE(std::abs(d->qpos[0]), 110.0 * kDegree + 1e-12);
    EXPECT_LE(std::abs(d->qpos[1]), 110.0 * kDegree + 1e-12);
    EXPECT_LE(std::abs(d->qpos[2]), M_PI);
    for (int j = 0; j < 3; ++j) EXPECT_EQ(d->qvel[j], 0.0);
  }
  EXPECT_GT(rejected_somewhere, 0);  // the rejection branch ran for some seed
}

TEST(FingerSpin, ObservationComesFromSensors) {
  const auto env = make_env(kTask, EnvOptions{});
  env->reset(2);
  TimeStep step;
  for (int i = 0; i < 20; ++i) step = env->step({1.0, -1.0});
  const Physics& physics = env->physics();
  const mjModel* m = physics.model();
  const mjData* d = physics.data();
  const int tip = physics.site_id("tip");
  const int spinner = physics.body_id("spinner");
  ASSERT_EQ(step.state.size(), 9u);
  EXPECT_EQ(step.state[0], d->qpos[0]);
  EXPECT_EQ(step.state[1], d->qpos[1]);
  EXPECT_NEAR(step.state[2], d->site_xpos[3 * tip + 0] - d->xpos[3 * spinner + 0], 1e-12);
  EXPECT_NEAR(step.state[3], d->site_xpos[3 * tip + 2] - d->xpos[3 * spinner + 2], 1e-12);
  EXPECT_EQ(step.state[4], d->qvel[0]);
  EXPECT_EQ(step.state[5], d->qvel[1]);
  EXPECT_EQ(step.state[6], d->qvel[2]);
  EXPECT_EQ(step.state[7], std::log1p(d->sensordata[m->sensor_adr[physics.sensor_id("touchtop")]]));
  EXPECT_EQ(step.state[8], std::log1p(d->sensordata[m->sensor_adr[physics.sensor_id("touchbottom")]]));
  // The tip is 0.13 from the spinner's axis, whatever the angle.
  EXPECT_NEAR(std::hypot(step.state[2], step.state[3]), 0.13, 1e-9);
}

TEST(FingerSpin, RewardIsOneWhenSpinningAtLeast15RadPerSecondNegative) {
  const auto env = make_env(kTask, EnvOptions{});
  env->reset(0);
  Physics& physics = env->physics();
  const Task& task = env->task();
  auto reward_at = [&](double hinge_velocity) {
    physics.joint_qvel("hinge") = hinge_velocity;
    physics.forward_without_actuation();
    return task.reward(physics);
  };
  EXPECT_EQ(reward_at(-20.0), 1.0);
  EXPECT_EQ(reward_at(-15.0), 1.0);  // <= -15 counts
  EXPECT_EQ(reward_at(-14.999), 0.0);
  EXPECT_EQ(reward_at(-10.0), 0.0);
  EXPECT_EQ(reward_at(0.0), 0.0);
  EXPECT_EQ(reward_at(20.0), 0.0);  // the wrong direction earns nothing
}

}  // namespace
}  // namespace skipframe
