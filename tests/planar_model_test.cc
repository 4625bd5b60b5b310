#include "walkopt/planar_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "walkopt/kinematics.h"

namespace walkopt {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;

TEST(PlanarModelTest, PresetsAreValidWithTheSeedsCoordinates) {
  std::string error;
  const PlanarModel seed = PlanarModel::SeedBiped();
  EXPECT_TRUE(seed.IsValid(&error)) << error;
  EXPECT_TRUE(seed.is_valid());
  EXPECT_EQ(seed.num_links(), 4);
  EXPECT_EQ(seed.num_coordinates(), 7);  // q in R^7
  EXPECT_EQ(seed.tip_link(), 3);
  EXPECT_EQ(seed.gravity(), 9.81);
  const PlanarModel five = PlanarModel::FiveLinkBiped();
  EXPECT_TRUE(five.IsValid(&error)) << error;
  EXPECT_EQ(five.num_coordinates(), 8);
  EXPECT_EQ(five.links()[five.tip_link()].name, "left_shank");
  const PlanarModel pendulum = PlanarModel::DoublePendulum();
  EXPECT_TRUE(pendulum.IsValid(&error)) << error;
  EXPECT_EQ(pendulum.num_coordinates(), 5);
  EXPECT_FALSE(PlanarModel().is_valid());
}

// RABBIT (Chevallereau et al. 2003; Westervelt, Grizzle, Koditschek 2003):
// tibia 0.4 m / 3.2 kg with its centre of mass 0.128 m below the knee,
// femur 0.4 m / 6.8 kg, 0.163 m below the hip, torso 0.625 m / 12 kg,
// 0.2 m above the hip; 32 kg in all.
TEST(PlanarModelTest, SeedBipedHasRabbitsLegs) {
  const PlanarModel seed = PlanarModel::SeedBiped();
  EXPECT_DOUBLE_EQ(seed.total_mass(), 20.0);
  // Standing straight: ankles at P0, hip above.
  const double q[7] = {0.0, 0.0, 0.0, kPi / 2.0, 0.0, -kPi, 0.0};
  KinematicsData<double> data;
  ComputeKinematics<double>(seed, q, nullptr, nullptr, &data);
  const double knee = 0.4, hip = 0.8;
  EXPECT_NEAR(data.P[1].y, knee, 1e-15);
  EXPECT_NEAR(data.P[2].y, hip, 1e-15);
  EXPECT_NEAR(data.P[3].y, knee, 1e-15);
  EXPECT_NEAR(data.P[4].y, 0.0, 1e-15);
  EXPECT_NEAR(data.C[0].y, knee - 0.128, 1e-15);  // right shank
  EXPECT_NEAR(data.C[1].y, hip - 0.163, 1e-15);   // right thigh
  EXPECT_NEAR(data.C[2].y, hip - 0.163, 1e-15);   // left thigh
  EXPECT_NEAR(data.C[3].y, knee - 0.128, 1e-15);  // left shank
  EXPECT_DOUBLE_EQ(seed.links()[0].mass, 3.2);
  EXPECT_DOUBLE_EQ(seed.links()[1].mass, 6.8);
  EXPECT_DOUBLE_EQ(seed.links()[2].mass, 6.8);
  EXPECT_DOUBLE_EQ(seed.links()[3].mass, 3.2);
  for (const Link& link : seed.links()) EXPECT_EQ(link.inertia, 0.0);

  const PlanarModel five = PlanarModel::FiveLinkBiped();
  EXPECT_DOUBLE_EQ(five.total_mass(), 32.0);
  const double q5[8] = {0.0, 0.0, 0.0, kPi / 2.0, 0.0, 0.0, -kPi, 0.0};
  ComputeKinematics<double>(five, q5, nullptr, nullptr, &data);
  EXPECT_NEAR(data.C[2].y, hip + 0.2, 1e-15);    // trunk mass
  EXPECT_NEAR(data.P[3].y, hip + 0.625, 1e-15);  // top of the trunk
  EXPECT_NEAR(data.P[4].y, knee, 1e-15);         // left knee, off the hip
  EXPECT_NEAR(data.C[3].y, hip - 0.163, 1e-15);
  EXPECT_NEAR(data.P[5].y, 0.0, 1e-15);  // left ankle
}

TEST(PlanarModelTest, MirroredLinksMatch) {
  for (const PlanarModel& model :
       {PlanarModel::SeedBiped(), PlanarModel::FiveLinkBiped()}) {
    for (int i = 0; i < model.num_links(); ++i) {
      const Link& link = model.links()[i];
      if (link.mirror < 0) continue;
      const Link& other = model.links()[link.mirror];
      EXPECT_EQ(other.mirror, i);
      EXPECT_EQ(link.length, other.length);
      EXPECT_EQ(link.mass, other.mass);
      EXPECT_TRUE(link.mirror_reversed);
      // Traversed the other way, the mass sits at the complementary place.
      EXPECT_NEAR(link.mass_position, other.length - other.mass_position,
                  1e-15);
    }
  }
}

// Limits (docs/model.md): AAOS ranges of motion, knee 0..135 deg, hip
// flexion 120 deg and extension 30 deg; a stance knee flexes with q > 0, a
// swing knee with q < 0, and a mirrored knee swaps the two.
TEST(PlanarModelTest, JointLimitsAreAnatomicalAndMirrorSymmetric) {
  const PlanarModel seed = PlanarModel::SeedBiped();
  const std::vector<Link>& links = seed.links();
  EXPECT_EQ(links[0].joint_min, 0.0);
  EXPECT_NEAR(links[0].joint_max, kPi, 1e-15);
  EXPECT_EQ(links[1].joint_min, 0.0);
  EXPECT_NEAR(links[1].joint_max, 135 * kDegree, 1e-15);
  EXPECT_NEAR(links[3].joint_min, -135 * kDegree, 1e-15);
  EXPECT_EQ(links[3].joint_max, 0.0);
  EXPECT_NEAR(links[2].joint_min, -kPi - 150 * kDegree, 1e-14);
  EXPECT_NEAR(links[2].joint_max, -kPi + 150 * kDegree, 1e-14);

  // A mid-stance posture (stance knee 20 deg, swing knee 40 deg flexed,
  // thighs 50 deg apart) lies inside every limit.
  const double posture[4] = {80 * kDegree, 20 * kDegree,
                             -kPi + 50 * kDegree - 20 * kDegree, -40 * kDegree};
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(posture[i], links[i].joint_min) << i;
    EXPECT_LE(posture[i], links[i].joint_max) << i;
  }
  // Read from the other ankle (phi'_i = phi_{3-i} + pi), the same posture
  // has relative angles -q, in reverse order, shifted by -2 pi at the hip:
  // the mirrored limits must hold it too.
  double phi[4], mirrored_phi[4], mirrored_q[4];
  phi[0] = posture[0];
  for (int i = 1; i < 4; ++i) phi[i] = phi[i - 1] + posture[i];
  for (int i = 0; i < 4; ++i) mirrored_phi[i] = phi[3 - i] + kPi;
  mirrored_q[0] = std::remainder(mirrored_phi[0], 2 * kPi);
  for (int i = 1; i < 4; ++i) {
    mirrored_q[i] = mirrored_phi[i] - mirrored_phi[i - 1];
  }
  mirrored_q[2] -= 2 * kPi;
  for (int i = 1; i < 4; ++i) {
    EXPECT_GE(mirrored_q[i], links[i].joint_min) << i;
    EXPECT_LE(mirrored_q[i], links[i].joint_max) << i;
  }

  const PlanarModel five = PlanarModel::FiveLinkBiped();
  EXPECT_NEAR(five.links()[2].joint_min, -120 * kDegree, 1e-15);  // trunk
  EXPECT_NEAR(five.links()[2].joint_max, 30 * kDegree, 1e-15);
  EXPECT_NEAR(five.links()[3].joint_min, -kPi - 30 * kDegree, 1e-14);
  EXPECT_NEAR(five.links()[3].joint_max, -kPi + 120 * kDegree, 1e-14);
  const PlanarModel pendulum = PlanarModel::DoublePendulum();
  for (const Link& link : pendulum.links()) {
    EXPECT_TRUE(std::isinf(link.joint_min) && std::isinf(link.joint_max));
  }
}

TEST(PlanarModelTest, ProximalPointsAndSubtrees) {
  const PlanarModel five = PlanarModel::FiveLinkBiped();
  EXPECT_EQ(five.proximal_point(0), 0);  // right shank at P0
  EXPECT_EQ(five.proximal_point(1), 1);  // right thigh at the knee
  EXPECT_EQ(five.proximal_point(2), 2);  // trunk at the hip
  EXPECT_EQ(five.proximal_point(3), 2);  // left thigh at the hip, too
  EXPECT_EQ(five.proximal_point(4), 4);  // left shank at the left knee
  EXPECT_TRUE(five.InSubtree(4, 2));     // the trunk carries the swing leg
  EXPECT_TRUE(five.InSubtree(4, 4));
  EXPECT_FALSE(five.InSubtree(2, 3));
  EXPECT_FALSE(five.InSubtree(1, 2));
  const PlanarModel seed = PlanarModel::SeedBiped();
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(seed.proximal_point(i), i);
    EXPECT_TRUE(seed.InSubtree(3, i));
  }
}

// Each broken model is refused with a message naming what is wrong.
TEST(PlanarModelTest, InvalidModelsAreReportedNotUsed) {
  auto expect_invalid = [](const PlanarModel& model, const std::string& word) {
    std::string error;
    EXPECT_FALSE(model.IsValid(&error)) << word;
    EXPECT_FALSE(model.is_valid()) << word;
    EXPECT_NE(error.find(word), std::string::npos) << error;
  };
  const std::vector<Link> good = PlanarModel::SeedBiped().links();
  auto with = [&good](int i, auto change) {
    std::vector<Link> links = good;
    change(&links[i]);
    return PlanarModel("broken", links, 3);
  };
  const double nan = std::nan("");
  expect_invalid(PlanarModel("none", {}, 0), "no links");
  expect_invalid(PlanarModel("many", std::vector<Link>(9, good[0]), 0),
                 "at most");
  expect_invalid(PlanarModel("tip", good, 4), "tip_link");
  expect_invalid(PlanarModel("tip", good, -1), "tip_link");
  expect_invalid(PlanarModel("gravity", good, 3, -9.81), "gravity");
  expect_invalid(PlanarModel("gravity", good, 3, nan), "gravity");
  expect_invalid(with(2, [](Link* l) { l->parent = 2; }), "parent");
  expect_invalid(with(0, [](Link* l) { l->parent = -2; }), "parent");
  expect_invalid(with(1, [](Link* l) { l->length = -0.4; }), "length");
  expect_invalid(with(1, [nan](Link* l) { l->length = nan; }), "right_thigh");
  expect_invalid(with(3, [](Link* l) { l->mass = -1.0; }), "mass");
  expect_invalid(with(3, [](Link* l) { l->mass_position = 0.5; }),
                 "mass_position");
  expect_invalid(with(0, [nan](Link* l) { l->inertia = nan; }), "inertia");
  expect_invalid(with(1, [](Link* l) { l->joint_min = 3.0; }), "joint_min");
  expect_invalid(with(1, [nan](Link* l) { l->joint_max = nan; }), "joint_min");
  // A root link's joint is P0 whatever the flag says.
  expect_invalid(with(0, [](Link* l) { l->attach_to_parent_proximal = true; }),
                 "attach_to_parent_proximal");
  expect_invalid(with(0, [](Link* l) { l->mirror = 1; }), "mutual");
  expect_invalid(with(0, [](Link* l) { l->mirror = 7; }), "mirror");
  // Reversed without a mirror: the guess would index link -1.
  std::vector<Link> unmirrored = good;
  for (Link& link : unmirrored) link.mirror = -1;
  expect_invalid(PlanarModel("unmirrored", unmirrored, 3), "mirror_reversed");
  // A link reversed onto itself would turn half a revolution every step.
  std::vector<Link> self = PlanarModel::FiveLinkBiped().links();
  self[2].mirror = 2;  // the trunk as its own mirror, reversed
  self[2].mirror_reversed = true;
  expect_invalid(PlanarModel("self", self, 4), "other than itself");
  // Legs of unequal length: the symmetry rows contradict the foot placement.
  expect_invalid(with(3, [](Link* l) { l->length = 0.5; }),
                 "length differs from its mirror's");
  // Names key the results' columns and the configs' link paths.
  expect_invalid(with(1, [](Link* l) { l->name = ""; }), "name must be");
  expect_invalid(with(1, [](Link* l) { l->name = "root"; }), "name must be");
  expect_invalid(with(1, [](Link* l) { l->name = "right.thigh"; }),
                 "name must be");
  expect_invalid(with(1, [](Link* l) { l->name = std::string(65, 'a'); }),
                 "name must be");
  expect_invalid(with(2, [&good](Link* l) { l->name = good[0].name; }),
                 "link 2 ('right_shank'): name already used by link 0");
  std::vector<Link> massless = good;
  for (const PlanarModel& model :
       {PlanarModel::SeedBiped(), PlanarModel::FiveLinkBiped(),
        PlanarModel::DoublePendulum()}) {
    EXPECT_TRUE(model.IsSymmetric(nullptr)) << model.name();
  }
  auto asymmetry = [](const PlanarModel& model) {
    std::string why;
    EXPECT_TRUE(model.is_valid()) << model.name();
    EXPECT_FALSE(model.IsSymmetric(&why)) << model.name();
    return why;
  };
  EXPECT_EQ(asymmetry(with(3, [](Link* l) { l->mass = 3.0; })),
            "links 'right_shank' and 'left_shank' are mirrors but differ in "
            "mass");
  EXPECT_EQ(asymmetry(with(1, [](Link* l) { l->inertia = 0.01; })),
            "links 'right_thigh' and 'left_thigh' are mirrors but differ in "
            "inertia");
  // The stance thigh's mass is 0.163 m below the hip only if its own
  // mass_position, from the knee, is 0.4 - 0.163: 0.163 from the knee puts
  // it elsewhere, and so does a small offset.
  for (double position : {0.163, 0.2370001}) {
    EXPECT_EQ(asymmetry(with(
                  1, [position](Link* l) { l->mass_position = position; })),
              "links 'right_thigh' and 'left_thigh' are mirrors but differ in "
              "mass_position (a pair traversed reversed needs mass_position = "
              "length - the mirror's)")
        << position;
  }
  EXPECT_TRUE(
      with(1, [](Link* l) { l->mass_position = 0.237; }).IsSymmetric(nullptr));
  for (Link& link : massless) link.mass = 0.0;
  expect_invalid(PlanarModel("massless", massless, 3), "total mass");
  // Each mass finite, their sum not.
  std::vector<Link> heavy = good;
  for (Link& link : heavy) link.mass = 1e308;
  expect_invalid(PlanarModel("heavy", heavy, 3), "total mass must be finite");
}

}  // namespace
}  // namespace walkopt
