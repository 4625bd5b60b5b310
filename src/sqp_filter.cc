#include "sqp_filter.h"

#include <algorithm>
#include <cmath>

namespace walkopt {
namespace {

// Waechter & Biegler (2006), section 3.
constexpr double kGammaTheta = 1e-5;
constexpr double kGammaF = 1e-5;
constexpr double kSwitchingDelta = 1.0;
constexpr double kSwitchingExponentTheta = 1.1;
constexpr double kSwitchingExponentF = 2.3;

// A tenth of IPOPT's bound on the violation: an elastic QP's step may
// trade violation for objective at a small penalty, as a barrier step
// cannot (HS072, docs/solver.md, section 5).
constexpr double kThetaMaxOverTheta0 = 1e3;

}  // namespace

void SqpFilter::Reset(double theta0) {
  entries_.clear();
  theta_max_ = kThetaMaxOverTheta0 * std::max(1.0, theta0);
  theta_min_ = 1e-4 * std::max(1.0, theta0);
}

bool SqpFilter::Dominated(double theta, double f) const {
  for (const Entry& e : entries_) {
    if (theta >= e.theta && f >= e.f) return true;
  }
  return false;
}

bool SqpFilter::Accepts(double theta, double f, double gradient_step,
                        double alpha, double theta_trial, double f_trial,
                        double armijo, bool* f_type) const {
  *f_type = false;
  if (!std::isfinite(theta_trial) || !std::isfinite(f_trial)) return false;
  if (theta_trial > theta_max_ || Dominated(theta_trial, f_trial)) {
    return false;
  }
  const bool switching =
      gradient_step < 0.0 &&
      alpha * std::pow(-gradient_step, kSwitchingExponentF) >
          kSwitchingDelta * std::pow(theta, kSwitchingExponentTheta);
  if (theta <= theta_min_ && switching) {
    *f_type = true;
    return f_trial <= f + armijo * alpha * gradient_step;
  }
  return theta_trial <= (1.0 - kGammaTheta) * theta ||
         f_trial <= f - kGammaF * theta;
}

void SqpFilter::Add(double theta, double f) {
  const Entry entry{(1.0 - kGammaTheta) * theta, f - kGammaF * theta};
  // Entries the new one dominates are redundant.
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                [&](const Entry& e) {
                                  return e.theta >= entry.theta &&
                                         e.f >= entry.f;
                                }),
                 entries_.end());
  entries_.push_back(entry);
}

}  // namespace walkopt
