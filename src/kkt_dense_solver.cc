// The dense reference backend: an eigendecomposition gives the inertia
// exactly (up to a relative zero threshold) and a solve independent of any
// pivoting order. O(n^3): for tests and comparisons on small systems only.
#include <Eigen/Dense>
#include <cmath>

#include "kkt_solver.h"

namespace walkopt {
namespace {

class DenseKktSolver : public KktSolver {
 public:
  bool Analyze(int dimension, const std::vector<int>& rows,
               const std::vector<int>& cols) override {
    analyzed_ = pattern_.Build(dimension, rows, cols, &error_);
    return analyzed_;
  }

  bool Factorize(const double* values) override {
    if (!analyzed_) {
      error_ = "Factorize before Analyze";
      return false;
    }
    const int n = pattern_.dimension;
    slots_.resize(pattern_.num_slots());
    pattern_.Gather(values, slots_.data());
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (int j = 0; j < n; ++j) {
      for (int s = pattern_.col_start[j]; s < pattern_.col_start[j + 1]; ++s) {
        a(pattern_.row_index[s], j) = slots_[s];
        a(j, pattern_.row_index[s]) = slots_[s];
      }
    }
    if (!a.allFinite()) {
      error_ = "non-finite matrix entry";
      return false;
    }
    eigen_.compute(a);
    if (eigen_.info() != Eigen::Success) {
      error_ = "eigendecomposition failed";
      return false;
    }
    const Eigen::VectorXd& lambda = eigen_.eigenvalues();
    const double scale = n > 0 ? lambda.cwiseAbs().maxCoeff() : 0.0;
    threshold_ = 1e-13 * std::max(scale, 1e-300);
    inertia_ = Inertia();
    for (int i = 0; i < n; ++i) {
      if (lambda[i] > threshold_) {
        ++inertia_.positive;
      } else if (lambda[i] < -threshold_) {
        ++inertia_.negative;
      } else {
        ++inertia_.zero;
      }
    }
    factorized_ = true;
    return true;
  }

  Inertia inertia() const override { return inertia_; }

  bool Solve(const double* rhs, double* x, double* relative_residual) override {
    if (!CanSolve(factorized_, inertia_, "Solve", &error_)) return false;
    const int n = pattern_.dimension;
    Eigen::Map<const Eigen::VectorXd> b(rhs, n);
    Eigen::Map<Eigen::VectorXd> sol(x, n);
    const Eigen::MatrixXd& v = eigen_.eigenvectors();
    sol = v * ((v.transpose() * b).cwiseQuotient(eigen_.eigenvalues()));
    if (relative_residual != nullptr) {
      Eigen::VectorXd ax(n);
      pattern_.Multiply(slots_.data(), x, ax.data());
      const double norm_a =
          n > 0 ? eigen_.eigenvalues().cwiseAbs().maxCoeff() : 0.0;
      const double denominator =
          norm_a * sol.lpNorm<Eigen::Infinity>() + b.lpNorm<Eigen::Infinity>();
      *relative_residual =
          denominator > 0 ? (b - ax).lpNorm<Eigen::Infinity>() / denominator
                          : 0.0;
    }
    if (!sol.allFinite()) {
      error_ = "non-finite solution";
      return false;
    }
    return true;
  }

  bool InverseGram(const std::vector<SparseVector>& columns,
                   std::vector<double>* gram) override {
    if (!CanSolve(factorized_, inertia_, "InverseGram", &error_)) return false;
    const int n = pattern_.dimension;
    const int k = columns.size();
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, k);
    for (int c = 0; c < k; ++c) {
      for (const auto& [index, v] : columns[c]) b(index, c) += v;
    }
    const Eigen::MatrixXd y = eigen_.eigenvectors().transpose() * b;
    const Eigen::MatrixXd g =
        y.transpose() * eigen_.eigenvalues().cwiseInverse().asDiagonal() * y;
    gram->assign(g.data(), g.data() + g.size());
    return true;
  }

  int dimension() const override { return pattern_.dimension; }
  const std::string& error() const override { return error_; }

 private:
  SymmetricPattern pattern_;
  std::vector<double> slots_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen_;
  Inertia inertia_;
  double threshold_ = 0.0;
  bool analyzed_ = false;
  bool factorized_ = false;
  std::string error_;
};

}  // namespace

std::unique_ptr<KktSolver> CreateDenseKktSolver() {
  return std::make_unique<DenseKktSolver>();
}

}  // namespace walkopt
