// walkopt: the seed's contact model (eqs. 4-8) as templated residuals.
//
//   KinematicsData<T> data;
//   ComputeKinematics(model, q, qd, qdd, &data);
//   T tau[3 + PlanarModel::kMaxLinks];
//   InverseDynamics(model, data, lambda, tau);
//   ContactTerms<T> terms;
//   EvaluateContactTerms(model, coefficients, data, tau, lambda, sl, &terms);
//   // equalities: terms.normal_force (7), terms.friction (8),
//   //             terms.sliding_avoidance (6)
//   // inequalities (>= 0): terms.stance_normal, terms.swing_normal (4),
//   //             terms.stance_cone, terms.swing_cone (5)
//
// As in kinematics.h, data of an invalid model (or of another model) gives
// NaN terms, never a read past the data's points.
//
// Positions are taken relative to the stance ankle P0 (the seed holds P0 at
// the origin, so this is the same there): x4, y4 below mean P4 - P0, and the
// ground is the horizontal line through P0. Velocities are absolute (the
// ground is at rest). Every function is written in T only, so it compiles
// for double, ceres::Jet and nested Jets.
//
// Notes on the forms chosen (docs/model.md and formulation-notes):
//  - f2(xd) = -tanh(b xd) is the seed's -2 [1 / (1 + exp(-2 b xd)) - 1/2],
//    written without the overflow-prone exp.
//  - (7) is used multiplied by x4, never divided (x4 crosses 0 mid-swing):
//      r7 = x4 lambda_y - f1(y4) [Hd_G + x_G M (ydd_G + g) - y_G M xdd_G
//                                 - tau_3F].
//    With tau_3F from the same inverse dynamics, the bracket equals
//    x4 lambda_y - y4 lambda_x exactly (MomentBalanceBracket), so r7 is the
//    smoothed complementarity x4 lambda_y (1 - f1) + y4 lambda_x f1.
//  - Friction cones are squared, mu_S^2 N^2 - F^2 >= 0 (the seed's form),
//    which is smooth but also admits N < 0: keep the unilateral terms N >= 0
//    alongside. Its gradient vanishes at N = F = 0, so the walking-step
//    transcription imposes the cone's two faces mu_S N -+ F >= 0 instead
//    (docs/formulation.md); these terms remain for analysis and tests.
#ifndef WALKOPT_CONTACT_TERMS_H_
#define WALKOPT_CONTACT_TERMS_H_

#include <cmath>
#include <string>

#include "walkopt/kinematics.h"
#include "walkopt/planar_model.h"
#include "walkopt/scalar.h"

namespace walkopt {

// Coefficients of the contact model. Defaults are the project's Table 1
// values (walking_step_options.h ContactParameters carries the same).
struct ContactCoefficients {
  double mu_static = 0.8;            // mu_S in (5) (>= 0)
  double mu_dynamic = 0.6;           // mu_D in (8) (>= 0)
  double contact_sharpness = 1e5;    // a in f1, 1/m^2 (> 0)
  double sliding_sharpness = 100.0;  // b in f2, s/m (> 0)

  bool IsValid(std::string* error) const {
    auto fail = [error](const char* message) {
      if (error != nullptr) *error = message;
      return false;
    };
    if (!(mu_static >= 0.0) || !std::isfinite(mu_static)) {
      return fail("mu_static must be finite and >= 0");
    }
    if (!(mu_dynamic >= 0.0) || !std::isfinite(mu_dynamic)) {
      return fail("mu_dynamic must be finite and >= 0");
    }
    if (!(contact_sharpness > 0.0) || !std::isfinite(contact_sharpness)) {
      return fail("contact_sharpness must be finite and > 0");
    }
    if (!(sliding_sharpness > 0.0) || !std::isfinite(sliding_sharpness)) {
      return fail("sliding_sharpness must be finite and > 0");
    }
    return true;
  }
};

// f1(y) = exp(-a y^2): 1 on the ground, 0 well above (or below) it.
template <typename T>
T ContactGate(const T& y, double a) {
  using std::exp;
  return exp(Scale(-a, y) * y);
}

// f2(xd) = -tanh(b xd): the direction of friction against sliding at xd.
template <typename T>
T SlidingDirection(const T& xd, double b) {
  using std::tanh;
  return -tanh(Scale(b, xd));
}

namespace contact_terms_internal {

// Whether `data` holds this model's points, the tip's among them.
template <typename T>
bool HasTip(const PlanarModel& model, const KinematicsData<T>& data) {
  return model.is_valid() && data.num_links == model.num_links();
}

}  // namespace contact_terms_internal

// Hd_G + x_G M (ydd_G + g) - y_G M xdd_G - tau_3F, positions relative to P0:
// the moment about P0 that the tip force must supply, i.e. x4 lambda_y -
// y4 lambda_x when tau_3F comes from the same inverse dynamics.
template <typename T>
T MomentBalanceBracket(const PlanarModel& model, const KinematicsData<T>& data,
                       const T& tau_3F) {
  const double mass = model.total_mass();
  const T g = Constant<T>(model.gravity());
  const Point2<T> G = Difference(data.G, data.P[0]);
  return data.Hd_G + Scale(mass, G.x) * (data.Gdd.y + g) -
         Scale(mass, G.y) * data.Gdd.x - tau_3F;
}

// r7 = x4 lambda_y - f1(y4) * MomentBalanceBracket: eq. (7) times x4.
template <typename T>
T NormalForceResidual(const PlanarModel& model, const KinematicsData<T>& data,
                      const T& tau_3F, const T* lambda, double a) {
  if (!contact_terms_internal::HasTip(model, data)) {
    return Constant<T>(std::nan(""));
  }
  const Point2<T> tip = Difference(data.P[model.tip_link() + 1], data.P[0]);
  return tip.x * lambda[1] -
         ContactGate(tip.y, a) * MomentBalanceBracket(model, data, tau_3F);
}

// r8 = xd4 (lambda_x - mu_D lambda_y f2(xd4)): eq. (8).
template <typename T>
T FrictionResidual(const T& xd4, const T* lambda, double mu_dynamic, double b) {
  return xd4 *
         (lambda[0] - Scale(mu_dynamic, lambda[1]) * SlidingDirection(xd4, b));
}

// mu_S^2 N^2 - F^2: eq. (5), >= 0 inside the cone.
template <typename T>
T FrictionConeMargin(const T& normal, const T& tangential, double mu_static) {
  return Scale(mu_static * mu_static, normal) * normal -
         tangential * tangential;
}

// lambda_y (x4 - sl): eq. (6), zero once the foot is loaded at x4 = sl.
template <typename T>
T SlidingAvoidanceResidual(const T& lambda_y, const T& x4, const T& sl) {
  return lambda_y * (x4 - sl);
}

template <typename T>
struct ContactTerms {
  // Equalities (= 0).
  T normal_force = T();       // r7
  T friction = T();           // r8
  T sliding_avoidance = T();  // (6)
  // Inequalities (>= 0).
  T stance_normal = T();  // tau_2F, (4)
  T swing_normal = T();   // lambda_y, (4)
  T stance_cone = T();    // mu_S^2 tau_2F^2 - tau_1F^2, (5)
  T swing_cone = T();     // mu_S^2 lambda_y^2 - lambda_x^2, (5)
};

// Every contact term at one time. tau comes from InverseDynamics(model,
// data, lambda, tau); sl is the half step, m.
template <typename T>
void EvaluateContactTerms(const PlanarModel& model,
                          const ContactCoefficients& coefficients,
                          const KinematicsData<T>& data, const T* tau,
                          const T* lambda, const T& sl,
                          ContactTerms<T>* terms) {
  if (!contact_terms_internal::HasTip(model, data)) {
    const T nan = Constant<T>(std::nan(""));
    *terms = {nan, nan, nan, nan, nan, nan, nan};
    return;
  }
  const int tip = model.tip_link();
  const T x4 = data.P[tip + 1].x - data.P[0].x;
  terms->normal_force = NormalForceResidual(model, data, tau[2], lambda,
                                            coefficients.contact_sharpness);
  terms->friction =
      FrictionResidual(data.Pd[tip + 1].x, lambda, coefficients.mu_dynamic,
                       coefficients.sliding_sharpness);
  terms->sliding_avoidance = SlidingAvoidanceResidual(lambda[1], x4, sl);
  terms->stance_normal = tau[1];
  terms->swing_normal = lambda[1];
  terms->stance_cone =
      FrictionConeMargin(tau[1], tau[0], coefficients.mu_static);
  terms->swing_cone =
      FrictionConeMargin(lambda[1], lambda[0], coefficients.mu_static);
}

}  // namespace walkopt

#endif  // WALKOPT_CONTACT_TERMS_H_
