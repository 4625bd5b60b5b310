// Physics invariants of the kinematics, inverse dynamics and contact terms,
// each checked against something computed another way.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "finite_difference.h"
#include "walkopt/contact_terms.h"
#include "walkopt/forward_dynamics.h"
#include "walkopt/inverse_dynamics.h"
#include "walkopt/kinematics.h"
#include "walkopt/planar_model.h"

namespace walkopt {
namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

constexpr double kPi = 3.14159265358979323846;

Link MakeLink(const char* name, int parent, double length, double mass,
              double position, double inertia, bool at_proximal = false) {
  Link link;
  link.name = name;
  link.parent = parent;
  link.length = length;
  link.mass = mass;
  link.mass_position = position;
  link.inertia = inertia;
  link.attach_to_parent_proximal = at_proximal;
  return link;
}

// Inertias, a branch, a joint at its parent's proximal end, a tip inside a
// branch.
PlanarModel BranchedTree() {
  return PlanarModel("branched_tree",
                     {MakeLink("a", -1, 0.7, 2.0, 0.3, 0.05),
                      MakeLink("b", 0, 0.5, 1.5, 0.5, 0.02),
                      MakeLink("c", 1, 0.4, 0.8, 0.1, 0.01, true),
                      MakeLink("d", 1, 0.6, 1.1, 0.45, 0.03),
                      MakeLink("e", 2, 0.3, 0.5, 0.3, 0.0)},
                     4, 9.81);
}

// An arm with unequal links, off-centre masses and inertias.
PlanarModel TwoLinkArm() {
  return PlanarModel("two_link_arm",
                     {MakeLink("upper", -1, 0.9, 2.5, 0.35, 0.07),
                      MakeLink("lower", 0, 0.6, 1.2, 0.42, 0.03)},
                     1, 9.81);
}

std::vector<PlanarModel> AllModels() {
  return {PlanarModel::DoublePendulum(), PlanarModel::SeedBiped(),
          PlanarModel::FiveLinkBiped(), BranchedTree(), TwoLinkArm()};
}

struct State {
  Vector q, qd, qdd;
  Eigen::Vector2d lambda;
};

State RandomState(const PlanarModel& model, std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const int nc = model.num_coordinates();
  State s{Vector(nc), Vector(nc), Vector(nc), Eigen::Vector2d()};
  for (int k = 0; k < nc; ++k) {
    s.q[k] = k < 2 ? unit(*rng) : kPi * unit(*rng);
    s.qd[k] = 3.0 * unit(*rng);
    s.qdd[k] = 10.0 * unit(*rng);
  }
  s.lambda = {150.0 * unit(*rng), 150.0 * unit(*rng)};
  return s;
}

Vector Tau(const PlanarModel& model, const Vector& q, const Vector& qd,
           const Vector& qdd, const Eigen::Vector2d& lambda) {
  Vector tau(model.num_coordinates());
  KinematicsData<double> data;
  InverseDynamics<double>(model, q.data(), qd.data(), qdd.data(), lambda.data(),
                          tau.data(), &data);
  return tau;
}

Matrix TipJacobianMatrix(const PlanarModel& model, const Vector& q) {
  Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::RowMajor> J(
      2, model.num_coordinates());
  TipJacobian<double>(model, q.data(), J.data());
  return J;
}

Matrix Mass(const PlanarModel& model, const Vector& q) {
  Matrix M;
  MassMatrix(model, q.data(), &M);
  return M;
}

PlanarModel WithoutGravity(const PlanarModel& model) {
  return PlanarModel(model.name(), model.links(), model.tip_link(), 0.0);
}

// ------------------------------------------------------------ mass matrix --

Matrix Block(const Matrix& M, const std::vector<int>& keep) {
  const int n = static_cast<int>(keep.size());
  Matrix block(n, n);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) block(a, b) = M(keep[a], keep[b]);
  }
  return block;
}

double SmallestEigenvalue(const Matrix& M) {
  return Eigen::SelfAdjointEigenSolver<Matrix>(M).eigenvalues().minCoeff();
}

TEST(MassMatrixTest, SymmetricPositiveSemiDefiniteAndDefiniteOnJoints) {
  std::mt19937 rng(1);
  for (const PlanarModel& model : AllModels()) {
    const int nc = model.num_coordinates();
    std::vector<int> joints, all_but_rot0;
    for (int k = 0; k < nc; ++k) {
      if (k >= 3) joints.push_back(k);
      if (k != 2) all_but_rot0.push_back(k);
    }
    // The double pendulum's masses sit at its joints, so with P0 free it
    // has a massless motion; every other model's masses pin all of q but
    // rot0.
    const bool pinned = model.name() != "double_pendulum";
    for (int trial = 0; trial < 20; ++trial) {
      const Matrix M = Mass(model, RandomState(model, &rng).q);
      const double scale = M.cwiseAbs().maxCoeff();
      EXPECT_LE((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-14 * scale);
      EXPECT_GT(SmallestEigenvalue(M), -1e-13 * scale) << model.name();
      // rot0 and q_1 rotate the same bodies: M is singular along e2 - e3.
      Vector redundant = Vector::Zero(nc);
      redundant[2] = 1.0;
      redundant[3] = -1.0;
      EXPECT_LE((M * redundant).norm(), 1e-13 * scale) << model.name();
      // With the root held, the joint block is the arm's inertia: SPD.
      EXPECT_GT(SmallestEigenvalue(Block(M, joints)), 1e-6 * scale)
          << model.name();
      if (pinned) {
        EXPECT_GT(SmallestEigenvalue(Block(M, all_but_rot0)), 1e-6 * scale)
            << model.name();
      }
    }
  }
}

// ------------------------------------------------- inverse dynamics: forms --

// Lagrange's equations with every term computed another way: M from the
// point-mass Jacobians, the Coriolis and centrifugal terms from
// differences of M (V = dM/dt qd - 1/2 d(qd^T M qd)/dq), gravity from
// differences of the potential energy, and the tip term from TipJacobian.
TEST(InverseDynamicsTest, MatchesLagrangeEquationsFromEnergies) {
  std::mt19937 rng(2);
  for (const PlanarModel& model : AllModels()) {
    for (int trial = 0; trial < 10; ++trial) {
      const State s = RandomState(model, &rng);
      const Matrix M = Mass(model, s.q);
      const double h = 1e-5;
      const Matrix M_dot =
          (Mass(model, s.q + h * s.qd) - Mass(model, s.q - h * s.qd)) /
          (2.0 * h);
      auto kinetic_form = [&](const Vector& q) {
        return Vector::Constant(1, 0.5 * s.qd.dot(Mass(model, q) * s.qd));
      };
      auto potential = [&](const Vector& q) {
        return Vector::Constant(1, PotentialEnergy(model, q.data()));
      };
      const Vector dT_dq =
          numdiff::CentralDifferenceJacobian(kinetic_form, s.q).row(0);
      const Vector dV_dq =
          numdiff::CentralDifferenceJacobian(potential, s.q).row(0);
      const Vector expected =
          M * s.qdd + M_dot * s.qd - dT_dq + dV_dq -
          TipJacobianMatrix(model, s.q).transpose() * s.lambda;
      const Vector tau = Tau(model, s.q, s.qd, s.qdd, s.lambda);
      const double scale = expected.cwiseAbs().maxCoeff();
      EXPECT_LE((tau - expected).cwiseAbs().maxCoeff(), 1e-7 * scale)
          << model.name() << "\ntau      " << tau.transpose() << "\nexpected "
          << expected.transpose();
    }
  }
}

// The classic two-link arm, derived by hand from L = T - V with absolute
// first-link angle th1 = rot0 + q1 and relative elbow q2. A moving root
// enters as the effective gravity (xdd0, ydd0 + g).
TEST(InverseDynamicsTest, TwoLinkMatchesClosedFormLagrangian) {
  const PlanarModel model = TwoLinkArm();
  const double l1 = 0.9, m1 = 2.5, c1 = 0.35, I1 = 0.07;
  const double m2 = 1.2, c2 = 0.42, I2 = 0.03, l2 = 0.6;
  const double g = model.gravity();
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const State s = RandomState(model, &rng);
    const double th1 = s.q[2] + s.q[3], q2 = s.q[4], th12 = th1 + q2;
    const double w1 = s.qd[2] + s.qd[3], q2d = s.qd[4], w12 = w1 + q2d;
    const double a1 = s.qdd[2] + s.qdd[3], q2dd = s.qdd[4], a12 = a1 + q2dd;
    const double gx = s.qdd[0], gy = s.qdd[1] + g;
    const double lx = s.lambda[0], ly = s.lambda[1];

    const double M11 = m1 * c1 * c1 + I1 +
                       m2 * (l1 * l1 + c2 * c2 + 2 * l1 * c2 * std::cos(q2)) +
                       I2;
    const double M12 = m2 * (c2 * c2 + l1 * c2 * std::cos(q2)) + I2;
    const double M22 = m2 * c2 * c2 + I2;
    const double hh = m2 * l1 * c2 * std::sin(q2);
    const double G1 =
        (m1 * c1 + m2 * l1) * (gy * std::cos(th1) - gx * std::sin(th1)) +
        m2 * c2 * (gy * std::cos(th12) - gx * std::sin(th12));
    const double G2 = m2 * c2 * (gy * std::cos(th12) - gx * std::sin(th12));
    // Tip relative to the root and to the elbow.
    const double ex = l1 * std::cos(th1), ey = l1 * std::sin(th1);
    const double tx = ex + l2 * std::cos(th12), ty = ey + l2 * std::sin(th12);
    const double tau_th1 = M11 * a1 + M12 * q2dd -
                           hh * (2 * w1 * q2d + q2d * q2d) + G1 -
                           (tx * ly - ty * lx);
    const double tau_q2 = M12 * a1 + M22 * q2dd + hh * w1 * w1 + G2 -
                          ((tx - ex) * ly - (ty - ey) * lx);
    // Root forces: d/dt of the total momentum, plus weight, minus lambda.
    const double x1dd = -c1 * (std::sin(th1) * a1 + std::cos(th1) * w1 * w1);
    const double y1dd = c1 * (std::cos(th1) * a1 - std::sin(th1) * w1 * w1);
    const double x2dd =
        -l1 * (std::sin(th1) * a1 + std::cos(th1) * w1 * w1) -
        c2 * (std::sin(th12) * a12 + std::cos(th12) * w12 * w12);
    const double y2dd =
        l1 * (std::cos(th1) * a1 - std::sin(th1) * w1 * w1) +
        c2 * (std::cos(th12) * a12 - std::sin(th12) * w12 * w12);
    const double tau_x = (m1 + m2) * gx + m1 * x1dd + m2 * x2dd - lx;
    const double tau_y = (m1 + m2) * gy + m1 * y1dd + m2 * y2dd - ly;

    const Vector tau = Tau(model, s.q, s.qd, s.qdd, s.lambda);
    const double tol = 1e-12 * (1.0 + tau.cwiseAbs().maxCoeff());
    EXPECT_NEAR(tau[0], tau_x, tol);
    EXPECT_NEAR(tau[1], tau_y, tol);
    EXPECT_NEAR(tau[2], tau_th1, tol);
    EXPECT_NEAR(tau[3], tau_th1, tol);
    EXPECT_NEAR(tau[4], tau_q2, tol);
  }
}

// Newton for the whole chain: the root force plus lambda accelerate the
// centre of mass against gravity, and tau[2] is the moment about P0.
TEST(InverseDynamicsTest, RootForcesAreNewtonsLawForTheCentreOfMass) {
  std::mt19937 rng(4);
  for (const PlanarModel& model : AllModels()) {
    const double mass = model.total_mass();
    for (int trial = 0; trial < 20; ++trial) {
      const State s = RandomState(model, &rng);
      KinematicsData<double> data;
      ComputeKinematics<double>(model, s.q.data(), s.qd.data(), s.qdd.data(),
                                &data);
      const Vector tau = Tau(model, s.q, s.qd, s.qdd, s.lambda);
      const double tol = 1e-11 * (1.0 + tau.cwiseAbs().maxCoeff());
      EXPECT_NEAR(tau[0] + s.lambda[0], mass * data.Gdd.x, tol);
      EXPECT_NEAR(tau[1] + s.lambda[1], mass * (data.Gdd.y + model.gravity()),
                  tol);
      // With the first link the only child of the root, rot0 and q_1 carry
      // the same moment: the seed's tau_3F = tau_1.
      EXPECT_NEAR(tau[2], tau[3], tol) << model.name();
    }
  }
}

TEST(InverseDynamicsTest, StaticStandingBipedCarriesItsWeight) {
  for (const PlanarModel& model :
       {PlanarModel::SeedBiped(), PlanarModel::FiveLinkBiped()}) {
    const int nc = model.num_coordinates();
    // Legs straight and vertical, both ankles at P0, trunk upright.
    Vector q = Vector::Zero(nc);
    q[3] = kPi / 2.0;  // stance shank up
    if (nc == 7) {
      q[5] = -kPi;  // swing thigh down from the hip
    } else {
      q[6] = -kPi;  // swing thigh down from the (upright) trunk
    }
    const Vector zero = Vector::Zero(nc);
    const Vector tau = Tau(model, q, zero, zero, Eigen::Vector2d::Zero());
    const double weight = model.total_mass() * model.gravity();
    EXPECT_NEAR(tau[0], 0.0, 1e-12 * weight);
    EXPECT_NEAR(tau[1], weight, 1e-12 * weight);
    for (int k = 2; k < nc; ++k) {
      EXPECT_NEAR(tau[k], 0.0, 1e-12 * weight) << model.name() << " " << k;
    }
    // Standing on both feet, lambda takes part of the load.
    const Eigen::Vector2d lambda(0.0, 0.3 * weight);
    const Vector shared = Tau(model, q, zero, zero, lambda);
    EXPECT_NEAR(shared[1] + lambda[1], weight, 1e-12 * weight);
  }
}

TEST(InverseDynamicsTest, StaticPosturesBalanceGravityMoments) {
  std::mt19937 rng(5);
  for (const PlanarModel& model : AllModels()) {
    for (int trial = 0; trial < 10; ++trial) {
      const State s = RandomState(model, &rng);
      const Vector zero = Vector::Zero(model.num_coordinates());
      const Vector tau = Tau(model, s.q, zero, zero, s.lambda);
      KinematicsData<double> data;
      ComputeKinematics<double>(model, s.q.data(), nullptr, nullptr, &data);
      const double weight = model.total_mass() * model.gravity();
      const Point2<double> G = Difference(data.G, data.P[0]);
      const Point2<double> tip =
          Difference(data.P[model.tip_link() + 1], data.P[0]);
      const double tol = 1e-11 * (weight + s.lambda.norm());
      EXPECT_NEAR(tau[0], -s.lambda[0], tol);
      EXPECT_NEAR(tau[1], weight - s.lambda[1], tol);
      EXPECT_NEAR(tau[2],
                  weight * G.x - (tip.x * s.lambda[1] - tip.y * s.lambda[0]),
                  tol);
    }
  }
}

TEST(InverseDynamicsTest, VelocityTermsVanishAtRestAndAreEvenInRate) {
  std::mt19937 rng(6);
  for (const PlanarModel& model : AllModels()) {
    const PlanarModel weightless = WithoutGravity(model);
    const int nc = model.num_coordinates();
    const Vector zero = Vector::Zero(nc);
    const Eigen::Vector2d no_force = Eigen::Vector2d::Zero();
    for (int trial = 0; trial < 10; ++trial) {
      const State s = RandomState(model, &rng);
      EXPECT_EQ(
          Tau(weightless, s.q, zero, zero, no_force).cwiseAbs().maxCoeff(),
          0.0);
      const Vector forward = Tau(model, s.q, s.qd, s.qdd, s.lambda);
      const Vector backward = Tau(model, s.q, -s.qd, s.qdd, s.lambda);
      EXPECT_LE((forward - backward).cwiseAbs().maxCoeff(),
                1e-12 * forward.cwiseAbs().maxCoeff());
      // At rest tau is affine in qdd with slope M.
      const Vector rest = Tau(model, s.q, zero, zero, s.lambda);
      const Vector accelerating = Tau(model, s.q, zero, s.qdd, s.lambda);
      const Vector Mqdd = Mass(model, s.q) * s.qdd;
      EXPECT_LE((accelerating - rest - Mqdd).cwiseAbs().maxCoeff(),
                1e-12 * Mqdd.cwiseAbs().maxCoeff());
    }
  }
}

TEST(InverseDynamicsTest, InvalidModelGivesNaNNotACrash) {
  const PlanarModel empty("empty", {}, 0);
  ASSERT_FALSE(empty.is_valid());
  double q[8] = {}, tau[3] = {0.0, 0.0, 0.0};
  KinematicsData<double> data;
  InverseDynamics<double>(empty, q, q, q, nullptr, tau, &data);
  EXPECT_EQ(data.num_links, 0);
  for (double t : tau) EXPECT_TRUE(std::isnan(t));
  double tip[2];
  TipPosition<double>(empty, q, tip);
  EXPECT_TRUE(std::isnan(tip[0]) && std::isnan(tip[1]));

  // Data computed for another model is refused too.
  const PlanarModel seed = PlanarModel::SeedBiped();
  const PlanarModel pendulum = PlanarModel::DoublePendulum();
  double q7[7] = {0, 0, 0, 1.0, 0.2, -3.0, -0.1}, tau5[5];
  ComputeKinematics<double>(seed, q7, nullptr, nullptr, &data);
  InverseDynamics<double>(pendulum, data, nullptr, tau5);
  for (double t : tau5) EXPECT_TRUE(std::isnan(t));
}

// The contact terms read the tip's point: of an invalid model, or of data
// of another model, they are NaN, not a read past the points.
TEST(ContactTermsTest, InvalidModelGivesNaNNotACrash) {
  const PlanarModel seed = PlanarModel::SeedBiped();
  const PlanarModel pendulum = PlanarModel::DoublePendulum();
  double q7[7] = {0, 0, 0, 1.0, 0.2, -3.0, -0.1}, tau[3 + 8] = {};
  const double lambda[2] = {1.0, 2.0};
  KinematicsData<double> data;
  for (const int tip : {17, -5, 1000}) {
    const PlanarModel bad_tip("bad_tip", seed.links(), tip);
    ASSERT_FALSE(bad_tip.is_valid()) << tip;
    ComputeKinematics<double>(bad_tip, q7, nullptr, nullptr, &data);
    ContactTerms<double> terms;
    EvaluateContactTerms<double>(bad_tip, ContactCoefficients(), data, tau,
                                 lambda, 0.3, &terms);
    for (double term :
         {terms.normal_force, terms.friction, terms.sliding_avoidance,
          terms.stance_normal, terms.swing_normal, terms.stance_cone,
          terms.swing_cone}) {
      EXPECT_TRUE(std::isnan(term)) << tip;
    }
    EXPECT_TRUE(std::isnan(
        NormalForceResidual<double>(bad_tip, data, 0.0, lambda, 1e5)));
  }
  ComputeKinematics<double>(seed, q7, nullptr, nullptr, &data);
  ContactTerms<double> terms;
  EvaluateContactTerms<double>(pendulum, ContactCoefficients(), data, tau,
                               lambda, 0.3, &terms);
  EXPECT_TRUE(std::isnan(terms.normal_force));
  EvaluateContactTerms<double>(seed, ContactCoefficients(), data, tau, lambda,
                               0.3, &terms);
  EXPECT_FALSE(std::isnan(terms.normal_force));
}

// ---------------------------------------------------------- kinematics --

// Rates and accelerations are time derivatives along q(t) = q + qd t +
// qdd t^2 / 2, checked by central differences in t.
TEST(KinematicsTest, RatesAreTimeDerivatives) {
  std::mt19937 rng(7);
  const double h = 1e-5;
  for (const PlanarModel& model : AllModels()) {
    const int n = model.num_links();
    for (int trial = 0; trial < 10; ++trial) {
      const State s = RandomState(model, &rng);
      KinematicsData<double> at[3];
      for (int k = 0; k < 3; ++k) {
        const double t = (k - 1) * h;
        const Vector q = s.q + s.qd * t + 0.5 * s.qdd * t * t;
        const Vector qd = s.qd + s.qdd * t;
        ComputeKinematics<double>(model, q.data(), qd.data(), s.qdd.data(),
                                  &at[k]);
      }
      const KinematicsData<double>& now = at[1];
      auto rate = [h](double before, double after) {
        return (after - before) / (2.0 * h);
      };
      // Truncation h^2/6 |d3/dt3| and rounding eps |f| / h: ~1e-8 here.
      auto expect_rate = [&rate](double derivative, double before,
                                 double after) {
        EXPECT_NEAR(derivative, rate(before, after),
                    1e-6 * (1.0 + std::abs(derivative)));
      };
      for (int i = 0; i <= n; ++i) {
        expect_rate(now.Pd[i].x, at[0].P[i].x, at[2].P[i].x);
        expect_rate(now.Pd[i].y, at[0].P[i].y, at[2].P[i].y);
        expect_rate(now.Pdd[i].x, at[0].Pd[i].x, at[2].Pd[i].x);
        expect_rate(now.Pdd[i].y, at[0].Pd[i].y, at[2].Pd[i].y);
      }
      for (int i = 0; i < n; ++i) {
        expect_rate(now.phid[i], at[0].phi[i], at[2].phi[i]);
        expect_rate(now.Cd[i].x, at[0].C[i].x, at[2].C[i].x);
        expect_rate(now.Cd[i].y, at[0].C[i].y, at[2].C[i].y);
        expect_rate(now.Cdd[i].x, at[0].Cd[i].x, at[2].Cd[i].x);
        expect_rate(now.Cdd[i].y, at[0].Cd[i].y, at[2].Cd[i].y);
      }
      expect_rate(now.Gd.x, at[0].G.x, at[2].G.x);
      expect_rate(now.Gd.y, at[0].G.y, at[2].G.y);
      expect_rate(now.Gdd.x, at[0].Gd.x, at[2].Gd.x);
      expect_rate(now.Gdd.y, at[0].Gd.y, at[2].Gd.y);
      expect_rate(now.Hd_G, at[0].H_G, at[2].H_G);
    }
  }
}

TEST(KinematicsTest, LinksHaveTheirLengthsAndMassesSitOnThem) {
  std::mt19937 rng(8);
  for (const PlanarModel& model : AllModels()) {
    const State s = RandomState(model, &rng);
    KinematicsData<double> data;
    ComputeKinematics<double>(model, s.q.data(), nullptr, nullptr, &data);
    for (int i = 0; i < model.num_links(); ++i) {
      const Link& link = model.links()[i];
      const Point2<double> a = data.P[model.proximal_point(i)];
      const Point2<double> b = data.P[i + 1];
      EXPECT_NEAR(std::hypot(b.x - a.x, b.y - a.y), link.length, 1e-14);
      EXPECT_NEAR(std::hypot(data.C[i].x - a.x, data.C[i].y - a.y),
                  link.mass_position, 1e-14);
      EXPECT_NEAR(std::atan2(b.y - a.y, b.x - a.x),
                  std::remainder(data.phi[i], 2 * kPi), 1e-12);
    }
  }
}

TEST(KinematicsTest, TipJacobianIsTheDerivativeOfTipPosition) {
  std::mt19937 rng(9);
  for (const PlanarModel& model : AllModels()) {
    for (int trial = 0; trial < 10; ++trial) {
      const State s = RandomState(model, &rng);
      auto tip = [&model](const Vector& q) {
        Vector p(2);
        TipPosition<double>(model, q.data(), p.data());
        return p;
      };
      const Matrix J = TipJacobianMatrix(model, s.q);
      const Matrix fd = numdiff::CentralDifferenceJacobian(tip, s.q);
      EXPECT_LE(numdiff::RowRelativeError(J, fd, 1e-6), 1e-8) << model.name();
      // And J qd is the tip velocity of the full kinematics.
      KinematicsData<double> data;
      ComputeKinematics<double>(model, s.q.data(), s.qd.data(), nullptr, &data);
      const Eigen::Vector2d v = J * s.qd;
      const Point2<double>& pd = data.Pd[model.tip_link() + 1];
      EXPECT_NEAR(v[0], pd.x, 1e-12 * (1.0 + v.norm()));
      EXPECT_NEAR(v[1], pd.y, 1e-12 * (1.0 + v.norm()));
    }
  }
}

TEST(KinematicsTest, KineticEnergyIsTheMassMatrixQuadraticForm) {
  std::mt19937 rng(10);
  for (const PlanarModel& model : AllModels()) {
    const State s = RandomState(model, &rng);
    const double from_M = 0.5 * s.qd.dot(Mass(model, s.q) * s.qd);
    EXPECT_NEAR(KineticEnergy(model, s.q.data(), s.qd.data()), from_M,
                1e-12 * from_M);
  }
}

// ------------------------------------------------- forward simulation --

struct Rk4Result {
  double max_energy_error = 0.0;
  double kinetic_min = 1e300, kinetic_max = 0.0;
  bool ok = true;
};

// Zero-torque RK4 with the root held fixed.
Rk4Result SimulateFreeSwing(const PlanarModel& model, Vector q, Vector qd,
                            double dt, int steps) {
  const int nc = model.num_coordinates();
  std::vector<bool> locked(nc, false);
  locked[0] = locked[1] = locked[2] = true;
  auto acceleration = [&](const Vector& position, const Vector& rate,
                          bool* ok) {
    Vector qdd(nc);
    *ok = *ok && ForwardDynamics(model, position.data(), rate.data(), nullptr,
                                 nullptr, locked, qdd.data());
    return qdd;
  };
  auto energy = [&](const Vector& position, const Vector& rate) {
    return KineticEnergy(model, position.data(), rate.data()) +
           PotentialEnergy(model, position.data());
  };
  Rk4Result result;
  const double e0 = energy(q, qd);
  double scale = 0.0;
  for (int step = 0; step < steps && result.ok; ++step) {
    const Vector a1 = acceleration(q, qd, &result.ok);
    const Vector v1 = qd;
    const Vector a2 =
        acceleration(q + 0.5 * dt * v1, qd + 0.5 * dt * a1, &result.ok);
    const Vector v2 = qd + 0.5 * dt * a1;
    const Vector a3 =
        acceleration(q + 0.5 * dt * v2, qd + 0.5 * dt * a2, &result.ok);
    const Vector v3 = qd + 0.5 * dt * a2;
    const Vector a4 = acceleration(q + dt * v3, qd + dt * a3, &result.ok);
    const Vector v4 = qd + dt * a3;
    q += dt / 6.0 * (v1 + 2.0 * v2 + 2.0 * v3 + v4);
    qd += dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    const double kinetic = KineticEnergy(model, q.data(), qd.data());
    result.kinetic_min = std::min(result.kinetic_min, kinetic);
    result.kinetic_max = std::max(result.kinetic_max, kinetic);
    scale = std::max(scale, kinetic);
    result.max_energy_error =
        std::max(result.max_energy_error, std::abs(energy(q, qd) - e0));
  }
  result.max_energy_error /= scale;
  return result;
}

TEST(ForwardSimulationTest, DoublePendulumConservesEnergy) {
  const PlanarModel model = PlanarModel::DoublePendulum();
  Vector q(5), qd(5);
  q << 0.0, 0.0, 0.0, -kPi / 2.0 + 1.2, 0.9;
  qd << 0.0, 0.0, 0.0, 0.5, -1.0;
  const Rk4Result result = SimulateFreeSwing(model, q, qd, 1e-3, 3000);
  ASSERT_TRUE(result.ok);
  // The swing really exchanges energy, so the check can fail.
  EXPECT_GT(result.kinetic_max - result.kinetic_min, 5.0);
  EXPECT_LT(result.max_energy_error, 1e-8);
}

TEST(ForwardSimulationTest, BranchedTreeWithInertiaConservesEnergy) {
  const PlanarModel model = BranchedTree();
  Vector q = Vector::Zero(8), qd = Vector::Zero(8);
  q.tail(5) << -1.0, 0.7, 2.0, -0.8, 0.4;
  qd.tail(5) << 0.3, -1.2, 0.8, 1.5, -2.0;
  const Rk4Result result = SimulateFreeSwing(model, q, qd, 5e-4, 4000);
  ASSERT_TRUE(result.ok);
  EXPECT_GT(result.kinetic_max - result.kinetic_min, 1.0);
  EXPECT_LT(result.max_energy_error, 1e-7);
}

TEST(ForwardSimulationTest, ReportsSingularOrMalformedInput) {
  const PlanarModel model = PlanarModel::SeedBiped();
  Vector q(7), qd = Vector::Zero(7), qdd = Vector::Ones(7);
  q << 0.0, 0.0, 0.0, 1.3, 0.4, -2.6, -0.5;  // bent: masses not collinear
  // Nothing locked: rot0 and q_1 are redundant, M is singular.
  EXPECT_FALSE(ForwardDynamics(model, q.data(), qd.data(), nullptr, nullptr, {},
                               qdd.data()));
  EXPECT_FALSE(ForwardDynamics(model, q.data(), qd.data(), nullptr, nullptr,
                               std::vector<bool>(3, true), qdd.data()));
  EXPECT_EQ(qdd, Vector::Ones(7));
  std::vector<bool> locked(7, false);
  locked[2] = true;
  EXPECT_TRUE(ForwardDynamics(model, q.data(), qd.data(), nullptr, nullptr,
                              locked, qdd.data()));
  // Free fall: the whole chain accelerates at -g, joints stay put.
  EXPECT_NEAR(qdd[0], 0.0, 1e-12);
  EXPECT_NEAR(qdd[1], -model.gravity(), 1e-12);
  for (int k = 3; k < 7; ++k) EXPECT_NEAR(qdd[k], 0.0, 1e-12);
}

// ------------------------------------------------------ contact terms --

// Formulation-notes: with tau_3F from the same inverse dynamics,
// x4 lambda_y = Hd_G + x_G M (ydd_G + g) - y_G M xdd_G - tau_3F + y4 lambda_x.
TEST(ContactTermsTest, MomentBalanceIdentityHoldsToRounding) {
  std::mt19937 rng(11);
  for (const PlanarModel& model : AllModels()) {
    for (int trial = 0; trial < 50; ++trial) {
      const State s = RandomState(model, &rng);
      KinematicsData<double> data;
      ComputeKinematics<double>(model, s.q.data(), s.qd.data(), s.qdd.data(),
                                &data);
      Vector tau(model.num_coordinates());
      InverseDynamics<double>(model, data, s.lambda.data(), tau.data());
      const Point2<double> tip =
          Difference(data.P[model.tip_link() + 1], data.P[0]);
      const double lhs = tip.x * s.lambda[1];
      const double rhs =
          MomentBalanceBracket(model, data, tau[2]) + tip.y * s.lambda[0];
      const double magnitude =
          std::abs(tau[2]) + std::abs(data.Hd_G) + std::abs(lhs) +
          model.total_mass() * model.gravity() *
              (std::abs(data.G.x) + std::abs(data.G.y) + 1.0);
      EXPECT_NEAR(lhs, rhs, 1e-13 * magnitude) << model.name();

      // So r7 is the smoothed complementarity of formulation-notes.
      const double a = 7.0;
      const double f1 = ContactGate(tip.y, a);
      const double r7 =
          NormalForceResidual(model, data, tau[2], s.lambda.data(), a);
      EXPECT_NEAR(r7, lhs * (1.0 - f1) + tip.y * s.lambda[0] * f1,
                  1e-13 * magnitude);
    }
  }
}

TEST(ContactTermsTest, SlidingDirectionIsTheSeedsLogisticForm) {
  for (double b : {1.0, 20.0, 100.0}) {
    for (double xd = -0.2; xd <= 0.2; xd += 0.001) {
      const double seed_form =
          -2.0 * (1.0 / (1.0 + std::exp(-2.0 * b * xd)) - 0.5);
      EXPECT_NEAR(SlidingDirection(xd, b), seed_form, 1e-15);
    }
  }
  // Far from zero the logistic form's exp overflows; tanh does not.
  EXPECT_EQ(SlidingDirection(1e3, 100.0), -1.0);
  EXPECT_EQ(SlidingDirection(-1e3, 100.0), 1.0);
}

TEST(ContactTermsTest, TermsHaveTheirPhysicalMeaning) {
  // f1: 1 on the ground, 1/e at y = 1/sqrt(a), symmetric.
  EXPECT_EQ(ContactGate(0.0, 1e5), 1.0);
  EXPECT_NEAR(ContactGate(1.0 / std::sqrt(1e5), 1e5), std::exp(-1.0), 1e-15);
  EXPECT_EQ(ContactGate(0.01, 1e5), ContactGate(-0.01, 1e5));
  // (8) holds for the dynamic friction force opposing the sliding.
  const double lambda[2] = {-0.6 * 300.0 * std::tanh(100.0 * 0.01), 300.0};
  EXPECT_NEAR(FrictionResidual(0.01, lambda, 0.6, 100.0), 0.0, 1e-12);
  const double wrong[2] = {-lambda[0], 300.0};
  EXPECT_GT(std::abs(FrictionResidual(0.01, wrong, 0.6, 100.0)), 1.0);
  // Inside, on and outside the cone.
  EXPECT_GT(FrictionConeMargin(100.0, 50.0, 0.8), 0.0);
  EXPECT_NEAR(FrictionConeMargin(100.0, -80.0, 0.8), 0.0, 1e-9);
  EXPECT_LT(FrictionConeMargin(100.0, 90.0, 0.8), 0.0);
  EXPECT_EQ(SlidingAvoidanceResidual(250.0, 0.3, 0.3), 0.0);
  EXPECT_EQ(SlidingAvoidanceResidual(0.0, 0.1, 0.3), 0.0);
  EXPECT_NEAR(SlidingAvoidanceResidual(250.0, 0.29, 0.3), -2.5, 1e-12);
}

TEST(ContactTermsTest, EvaluateContactTermsCollectsEveryTerm) {
  const PlanarModel model = PlanarModel::SeedBiped();
  std::mt19937 rng(12);
  const State s = RandomState(model, &rng);
  KinematicsData<double> data;
  ComputeKinematics<double>(model, s.q.data(), s.qd.data(), s.qdd.data(),
                            &data);
  Vector tau(7);
  InverseDynamics<double>(model, data, s.lambda.data(), tau.data());
  ContactCoefficients coefficients;
  coefficients.contact_sharpness = 3.0;
  ContactTerms<double> terms;
  const double sl = 0.3;
  EvaluateContactTerms(model, coefficients, data, tau.data(), s.lambda.data(),
                       sl, &terms);
  const Point2<double>& p4 = data.P[4];
  EXPECT_EQ(terms.normal_force,
            NormalForceResidual(model, data, tau[2], s.lambda.data(), 3.0));
  EXPECT_EQ(terms.friction,
            FrictionResidual(data.Pd[4].x, s.lambda.data(), 0.6, 100.0));
  EXPECT_EQ(terms.sliding_avoidance, s.lambda[1] * ((p4.x - data.P[0].x) - sl));
  EXPECT_EQ(terms.stance_normal, tau[1]);
  EXPECT_EQ(terms.swing_normal, s.lambda[1]);
  EXPECT_EQ(terms.stance_cone, FrictionConeMargin(tau[1], tau[0], 0.8));
  EXPECT_EQ(terms.swing_cone,
            FrictionConeMargin(s.lambda[1], s.lambda[0], 0.8));
}

TEST(ContactTermsTest, CoefficientsAreValidated) {
  ContactCoefficients coefficients;
  std::string error;
  EXPECT_TRUE(coefficients.IsValid(&error));
  coefficients.contact_sharpness = 0.0;
  EXPECT_FALSE(coefficients.IsValid(&error));
  EXPECT_NE(error.find("contact_sharpness"), std::string::npos);
  coefficients = ContactCoefficients();
  coefficients.mu_static = std::nan("");
  EXPECT_FALSE(coefficients.IsValid(&error));
  EXPECT_NE(error.find("mu_static"), std::string::npos);
  coefficients = ContactCoefficients();
  coefficients.sliding_sharpness = -1.0;
  EXPECT_FALSE(coefficients.IsValid(nullptr));
}

}  // namespace
}  // namespace walkopt
