// The starting points of the walking step (docs/formulation.md, "Initial
// guess" and "Grid sequencing"): the automatic initial guess, which needs no
// hand tuning, only sl_guess; and another grid's solution resampled.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "number_format.h"
#include "spline_fit.h"
#include "walking_step_functors.h"
#include "walkopt/walking_step_problem.h"

namespace walkopt {
namespace {

// At the ends of the step the legs reach this fraction of their length: a
// slightly bent knee, away from the singular straight leg.
constexpr double kLegExtension = 0.95;
// Extra absolute-angle excursion of the swing thigh (forward) and shank
// (flexed) at mid-step, rad, so the guessed swing foot clears the ground.
constexpr double kSwingThighLift = 0.3;
constexpr double kSwingShankFlex = -0.5;
// The guessed swing-foot load ramps up over this last fraction of T.
constexpr double kLoadingFraction = 0.25;
// Samples per control point of the least-squares spline fit (SplineFit
// weighs its end rows, value and rate at 0 and T, which carry the symmetry
// conditions).
constexpr int kSamplesPerControlPoint = 20;

struct Vec2 {
  double x, y;
};

// The leg links from P0 to the tip, root first: the links of that path that
// their mirror traverses reversed (a trunk on the path maps to itself).
std::vector<int> LegPath(const PlanarModel& model) {
  std::vector<int> path;
  for (int i = model.tip_link(); i >= 0; i = model.links()[i].parent) {
    if (model.links()[i].mirror_reversed) path.push_back(i);
  }
  std::reverse(path.begin(), path.end());
  return path;
}

// How far the hip may be from either foot: the shorter leg, nearly
// straight.
double LegReach(const PlanarModel& model, const std::vector<int>& path) {
  const std::vector<Link>& links = model.links();
  return kLegExtension *
         std::min(links[path[0]].length + links[path[1]].length,
                  links[path[2]].length + links[path[3]].length);
}

// Two-link inverse kinematics from a to b with the knee on the +x side of
// the segment: the absolute angles of the two links.
void TwoLinkAngles(Vec2 a, Vec2 b, double l1, double l2, double* phi1,
                   double* phi2) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double d = std::hypot(dx, dy);
  const double theta = std::atan2(dy, dx);
  const double cos_alpha =
      std::clamp((l1 * l1 + d * d - l2 * l2) / (2.0 * l1 * d), -1.0, 1.0);
  const double alpha = std::acos(cos_alpha);
  // The side of a -> b that points to +x: clockwise for an upward segment.
  const double side = dy > 0.0 ? -1.0 : 1.0;
  *phi1 = theta + side * alpha;
  const Vec2 knee{a.x + l1 * std::cos(*phi1), a.y + l1 * std::sin(*phi1)};
  *phi2 = std::atan2(b.y - knee.y, b.x - knee.x);
}

// Cubic Hermite interpolation of one angle on [0, T].
double Hermite(double p0, double p1, double v0, double v1, double t, double T,
               double* rate) {
  const double s = t / T;
  const double h00 = 2 * s * s * s - 3 * s * s + 1,
               h10 = s * s * s - 2 * s * s + s;
  const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
  const double d00 = (6 * s * s - 6 * s) / T, d10 = 3 * s * s - 4 * s + 1;
  const double d01 = (-6 * s * s + 6 * s) / T, d11 = 3 * s * s - 2 * s;
  *rate = d00 * p0 + d10 * v0 + d01 * p1 + d11 * v1;
  return h00 * p0 + h10 * T * v0 + h01 * p1 + h11 * T * v1;
}

struct GuessPostures {
  std::vector<double> phi_start, phi_end, rate_start, rate_end;
  std::vector<int> path;
};

// Why the guess cannot be built for this model and half step sl (its leg
// path, the four links mirror_reversed), or "" when it can; `key`, when
// given, receives the config key the reason is about.
std::string GuessError(const PlanarModel& model, const std::vector<int>& path,
                       double sl, std::string* key) {
  if (path.size() != 4) {
    int reversed = 0;
    for (const Link& link : model.links()) reversed += link.mirror_reversed;
    if (reversed == 4) {
      // Four leg links, and the tip is not at the end of both legs.
      if (key != nullptr) *key = "model.tip_link";
      return "the automatic initial guess needs the tip link at the end of "
             "the two legs (model '" +
             model.name() + "' has its 4 links with mirror_reversed: true, " +
             std::to_string(path.size()) +
             " of them between P0 and tip link '" +
             model.links()[model.tip_link()].name + "')";
    }
    if (key != nullptr) {
      // A mirrored link between P0 and the tip that lacks the flag.
      *key = "model";
      for (int i = model.tip_link(); i >= 0; i = model.links()[i].parent) {
        const Link& link = model.links()[i];
        if (!link.mirror_reversed && link.mirror >= 0 && link.mirror != i) {
          *key = "model.links." + link.name + ".mirror_reversed";
          break;
        }
      }
    }
    return "the automatic initial guess needs a biped: two 2-link legs from "
           "P0 to the tip, mirrored and reversed (model '" +
           model.name() + "' has " + std::to_string(path.size()) +
           " links with mirror_reversed: true between P0 and its tip link; "
           "the four leg links need it, docs/model.md)";
  }
  const double reach = LegReach(model, path);
  if (!(0.5 * sl < reach)) {
    if (key != nullptr) *key = "task.sl_guess";
    return "the guessed half step max(task.sl_guess, task.min_speed * "
           "task.period) = " +
           FormatPrintf("%.6g", sl) +
           " m is too long for the model's legs (it must be below " +
           FormatPrintf("%.6g", 2.0 * reach) + " m)";
  }
  return "";
}

GuessPostures SymmetricPostures(const PlanarModel& model, double sl) {
  GuessPostures p;
  p.path = LegPath(model);
  const std::string error = GuessError(model, p.path, sl, nullptr);
  if (!error.empty()) throw std::invalid_argument(error);
  const std::vector<Link>& links = model.links();
  const double l[4] = {links[p.path[0]].length, links[p.path[1]].length,
                       links[p.path[2]].length, links[p.path[3]].length};
  const double reach = LegReach(model, p.path);
  const Vec2 hip{-0.5 * sl, std::sqrt(reach * reach - 0.25 * sl * sl)};
  const int n = model.num_links();
  // Links off the leg path (a trunk) stand upright and still.
  p.phi_start.assign(n, M_PI / 2);
  p.phi_end.assign(n, M_PI / 2);
  p.rate_start.assign(n, 0.0);
  p.rate_end.assign(n, 0.0);
  double phi[4];
  TwoLinkAngles({0.0, 0.0}, hip, l[0], l[1], &phi[0], &phi[1]);
  TwoLinkAngles(hip, {-sl, 0.0}, l[2], l[3], &phi[2], &phi[3]);
  for (int k = 0; k < 4; ++k) p.phi_start[p.path[k]] = phi[k];
  // The mirrored end posture: phi_m(T) = phi_i(0) - shift_i.
  for (int k = 0; k < 4; ++k) {
    const int i = p.path[k];
    p.phi_end[links[i].mirror] = phi[k] - walking::MirrorShift(model, i);
  }
  return p;
}

}  // namespace

bool WalkingStepProblem::CanGuess(const WalkingStepOptions& options,
                                  std::string* error, std::string* key) {
  const double sl = std::max(options.task.sl_guess, SlLower(options.task));
  std::string error_key;
  const std::string reason =
      GuessError(options.model, LegPath(options.model), sl, &error_key);
  // The step is the larger of the two; the other key is not to blame.
  if (error_key == "task.sl_guess" && options.task.sl_guess < sl) {
    error_key = "task.min_speed";
  }
  if (error != nullptr) *error = reason;
  if (key != nullptr) *key = error_key;
  return reason.empty();
}

std::vector<double> WalkingStepProblem::InitialGuess() const {
  const PlanarModel& model = options_.model;
  const StepTask& task = options_.task;
  const double T = task.period;
  const double sl = std::max(task.sl_guess, sl_lower_);
  GuessPostures p = SymmetricPostures(model, sl);

  // Rates: the stance links turn at their mean rate; by symmetry each swing
  // link starts and ends with its mirror's rate.
  for (int k = 0; k < 2; ++k) {
    const int i = p.path[k];
    const int m = model.links()[i].mirror < 0 ? i : model.links()[i].mirror;
    const double rate = (p.phi_end[i] - p.phi_start[i]) / T;
    p.rate_start[i] = p.rate_end[i] = rate;
    p.rate_start[m] = p.rate_end[m] = rate;
  }
  const int swing_thigh = p.path[2], swing_shank = p.path[3];

  // Absolute angles on a dense grid, then relative joint angles.
  const int K = num_control_points_;
  const int samples = kSamplesPerControlPoint * K;
  const int n = num_joints_;
  const SplineFit fit(spline_, samples);
  std::vector<Eigen::VectorXd> q(n, Eigen::VectorXd(samples));
  std::vector<double> boundary_value[2], boundary_rate[2];
  for (int s = 0; s < samples; ++s) {
    const double t = fit.SampleTime(s);
    std::vector<double> phi(n), rate(n);
    const double bump = std::pow(std::sin(M_PI * t / T), 2);
    const double bump_rate = M_PI / T * std::sin(2.0 * M_PI * t / T);
    for (int i = 0; i < n; ++i) {
      phi[i] = Hermite(p.phi_start[i], p.phi_end[i], p.rate_start[i],
                       p.rate_end[i], t, T, &rate[i]);
    }
    phi[swing_thigh] += kSwingThighLift * bump;
    rate[swing_thigh] += kSwingThighLift * bump_rate;
    phi[swing_shank] += kSwingShankFlex * bump;
    rate[swing_shank] += kSwingShankFlex * bump_rate;
    for (int i = 0; i < n; ++i) {
      const int parent = model.links()[i].parent;
      q[i][s] = phi[i] - (parent < 0 ? 0.0 : phi[parent]);
      const double relative_rate = rate[i] - (parent < 0 ? 0.0 : rate[parent]);
      if (s == 0 || s == samples - 1) {
        const int end = s == 0 ? 0 : 1;
        boundary_value[end].push_back(q[i][s]);
        boundary_rate[end].push_back(relative_rate);
      }
    }
  }

  // Least-squares fit of each joint's control points.
  std::vector<double> x(nlp_->num_variables(), 0.0);
  for (int j = 0; j < n; ++j) {
    const Eigen::VectorXd c =
        fit.Solve(q[j], {boundary_value[0][j], boundary_value[1][j]},
                  {boundary_rate[0][j], boundary_rate[1][j]});
    for (int k = 0; k < K; ++k) x[control_point_index(j, k)] = c[k];
  }

  // lambda: zero in swing, then a smooth ramp to the body weight at T (the
  // stance foot is unloaded there, (3)).
  for (int h = 1; h < num_nodes(); ++h) {
    const double u = std::clamp(
        (node_time(h) / T - (1.0 - kLoadingFraction)) / kLoadingFraction, 0.0,
        1.0);
    x[lambda_y_index(h)] = u * u * (3.0 - 2.0 * u);  // in units of M g
  }
  x[sl_index_] = sl;
  x[slack_index_] = ComplementarityResidual(x);
  return x;
}

std::vector<double> WalkingStepProblem::Resample(
    const WalkingStepProblem& source, const std::vector<double>& x) {
  source.CheckSize(x, "Resample");
  if (source.num_joints_ != num_joints_ ||
      source.options_.task.period != options_.task.period) {
    throw std::invalid_argument(
        "resampling needs a solution of the same model and period");
  }
  const int K = num_control_points_;
  const SplineFit fit(spline_, kSamplesPerControlPoint *
                                   std::max(K, source.num_control_points_));
  const double T = options_.task.period;
  std::vector<double> y(nlp_->num_variables(), 0.0);
  for (int j = 0; j < num_joints_; ++j) {
    const double* points = &x[source.control_point_index(j, 0)];
    Eigen::VectorXd values(fit.num_samples());
    for (int s = 0; s < fit.num_samples(); ++s) {
      source.spline_.Evaluate(points, fit.SampleTime(s), &values[s], nullptr,
                              nullptr);
    }
    std::array<double, 2> end_values, end_rates;
    source.spline_.Evaluate(points, 0.0, &end_values[0], &end_rates[0],
                            nullptr);
    source.spline_.Evaluate(points, T, &end_values[1], &end_rates[1], nullptr);
    const Eigen::VectorXd c = fit.Solve(values, end_values, end_rates);
    for (int k = 0; k < K; ++k) y[control_point_index(j, k)] = c[k];
  }
  for (int h = 1; h < num_nodes(); ++h) {
    const std::array<double, 2> lambda = source.Lambda(x, node_time(h), 1.0);
    y[lambda_x_index(h)] = lambda[0];
    y[lambda_y_index(h)] = lambda[1];
  }
  y[sl_index_] = x[source.sl_index_];
  y[slack_index_] = ComplementarityResidual(y);
  return y;
}

}  // namespace walkopt
