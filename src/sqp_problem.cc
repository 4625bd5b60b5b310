#include "sqp_problem.h"

#include <algorithm>
#include <cmath>

#include "nlp_structure.h"
#include "scoped_timer.h"

namespace walkopt {
namespace {

bool AllFinite(const double* v, int size) {
  for (int i = 0; i < size; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace

template <class Evaluation>
bool SqpProblem::Guarded(Evaluation evaluation) {
  try {
    return evaluation();
  } catch (const std::exception& e) {
    if (exception_message_.empty()) exception_message_ = e.what();
  } catch (...) {
    if (exception_message_.empty()) exception_message_ = "unknown exception";
  }
  return false;
}

bool SqpProblem::Initialize(Nlp* nlp, std::string* error) {
  if (nlp == nullptr) {
    *error = "the NLP is null";
    return false;
  }
  NlpStructure structure;
  if (!ReadNlpStructure(*nlp, &structure, error)) return false;
  nlp_ = nlp;
  n_ = structure.n;
  m_ = structure.m;
  x_lower_ = std::move(structure.x_lower);
  x_upper_ = std::move(structure.x_upper);
  c_lower_unscaled_ = std::move(structure.c_lower);
  c_upper_unscaled_ = std::move(structure.c_upper);
  jac_rows_ = std::move(structure.jacobian_rows);
  jac_cols_ = std::move(structure.jacobian_cols);
  hess_rows_ = std::move(structure.hessian_rows);
  hess_cols_ = std::move(structure.hessian_cols);
  row_scale_.assign(m_, 1.0);
  objective_scale_ = 1.0;
  c_lower_ = c_lower_unscaled_;
  c_upper_ = c_upper_unscaled_;
  scaled_y_.resize(m_);
  return true;
}

bool SqpProblem::ComputeScaling(const double* x, bool enabled,
                                double max_gradient) {
  objective_scale_ = 1.0;
  std::fill(row_scale_.begin(), row_scale_.end(), 1.0);
  std::vector<double> g(n_), jac(jac_rows_.size());
  if (!EvalDerivatives(x, g.data(), jac.data())) return false;
  if (enabled) {
    double norm = 0.0;
    for (double v : g) norm = std::max(norm, std::abs(v));
    objective_scale_ = norm > max_gradient ? max_gradient / norm : 1.0;
    std::vector<double> row_norm(m_, 0.0);
    for (size_t k = 0; k < jac.size(); ++k) {
      row_norm[jac_rows_[k]] =
          std::max(row_norm[jac_rows_[k]], std::abs(jac[k]));
    }
    for (int i = 0; i < m_; ++i) {
      row_scale_[i] =
          row_norm[i] > max_gradient ? max_gradient / row_norm[i] : 1.0;
    }
  }
  for (int i = 0; i < m_; ++i) {
    c_lower_[i] = c_lower_unscaled_[i] * row_scale_[i];
    c_upper_[i] = c_upper_unscaled_[i] * row_scale_[i];
  }
  return true;
}

bool SqpProblem::EvalValues(const double* x, double* f, double* c) {
  ScopedTimer timer(&seconds_);
  return Guarded([&] { return Values(x, f, c); });
}

bool SqpProblem::Values(const double* x, double* f, double* c) {
  ++num_f_;
  if (!nlp_->EvalObjective(x, f) || !std::isfinite(*f)) return false;
  *f *= objective_scale_;
  if (m_ == 0) return true;
  ++num_c_;
  if (!nlp_->EvalConstraints(x, c) || !AllFinite(c, m_)) return false;
  for (int i = 0; i < m_; ++i) c[i] *= row_scale_[i];
  return true;
}

bool SqpProblem::EvalDerivatives(const double* x, double* g, double* jacobian) {
  ScopedTimer timer(&seconds_);
  return Guarded([&] { return Derivatives(x, g, jacobian); });
}

bool SqpProblem::Derivatives(const double* x, double* g, double* jacobian) {
  ++num_g_;
  if (!nlp_->EvalGradient(x, g) || !AllFinite(g, n_)) return false;
  for (int j = 0; j < n_; ++j) g[j] *= objective_scale_;
  if (jac_rows_.empty()) return true;
  ++num_j_;
  const int nnz = static_cast<int>(jac_rows_.size());
  if (!nlp_->EvalJacobian(x, jacobian) || !AllFinite(jacobian, nnz)) {
    return false;
  }
  for (int k = 0; k < nnz; ++k) jacobian[k] *= row_scale_[jac_rows_[k]];
  return true;
}

bool SqpProblem::EvalHessian(const double* x, const double* y, double* values) {
  ScopedTimer timer(&seconds_);
  ++num_h_;
  for (int i = 0; i < m_; ++i) scaled_y_[i] = y[i] * row_scale_[i];
  return Guarded([&] {
    return nlp_->EvalHessian(x, objective_scale_, scaled_y_.data(), values) &&
           AllFinite(values, static_cast<int>(hess_rows_.size()));
  });
}

bool SqpProblem::EvalPoint(SqpPoint* p) {
  p->c.resize(m_);
  p->g.resize(n_);
  p->jacobian.resize(jac_rows_.size());
  return EvalValues(p->x.data(), &p->f, p->c.data()) &&
         EvalDerivatives(p->x.data(), p->g.data(), p->jacobian.data());
}

void SqpProblem::JacobianTimes(const double* values, const double* x,
                               double* y) const {
  std::fill(y, y + m_, 0.0);
  for (size_t k = 0; k < jac_rows_.size(); ++k) {
    y[jac_rows_[k]] += values[k] * x[jac_cols_[k]];
  }
}

void SqpProblem::JacobianTransposeTimes(const double* values, const double* x,
                                        double* y) const {
  std::fill(y, y + n_, 0.0);
  for (size_t k = 0; k < jac_rows_.size(); ++k) {
    y[jac_cols_[k]] += values[k] * x[jac_rows_[k]];
  }
}

void SqpProblem::AddCountsTo(SolverSummary* summary) const {
  summary->num_objective_evaluations = num_f_;
  summary->num_gradient_evaluations = num_g_;
  summary->num_constraint_evaluations = num_c_;
  summary->num_jacobian_evaluations = num_j_;
  summary->num_hessian_evaluations = num_h_;
  summary->evaluation_seconds = seconds_;
}

}  // namespace walkopt
