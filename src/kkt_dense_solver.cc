// The dense reference backend: an eigendecomposition gives the inertia
// exactly (up to a relative zero threshold) and a solve independent of any
// pivoting order. O(n^3): for tests and comparisons on small systems only.
#include <Eigen/Dense>
#include <cmath>
#include <utility>
#include <vector>

#include "kkt_solver.h"

namespace walkopt {
namespace {

class DenseKktSolver : public KktSolver {
 public:
  bool Analyze(int dimension, const std::vector<int>& rows,
               const std::vector<int>& cols) override {
    analyzed_ = pattern_.Build(dimension, rows, cols, &error_);
    has_matrix_ = false;
    current_ = previous_ = Factorization();
    return analyzed_;
  }

  bool Factorize(const double* values) override {
    if (!analyzed_) {
      error_ = "Factorize before Analyze";
      return false;
    }
    matrix_slots_.resize(pattern_.num_slots());
    pattern_.Gather(values, matrix_slots_.data());
    has_matrix_ = true;
    std::swap(current_, previous_);  // overwrite the older one
    current_.slots = matrix_slots_;
    return Decompose();
  }

  bool FactorizeDiagonal(const double* diagonal) override {
    if (!has_matrix_) {
      error_ = "FactorizeDiagonal before Factorize";
      return false;
    }
    std::swap(current_, previous_);
    current_.slots = matrix_slots_;
    if (!pattern_.SetDiagonal(diagonal, current_.slots.data())) {
      current_.factorized = false;
      error_ = "a nonzero diagonal entry outside the pattern";
      return false;
    }
    return Decompose();
  }

  Inertia inertia() const override { return current_.inertia; }

  bool RevertFactorization() override {
    if (!previous_.factorized) {
      error_ = "no factorization to go back to";
      return false;
    }
    std::swap(current_, previous_);
    previous_.factorized = false;
    return true;
  }

  bool Solve(const double* rhs, double* x, double* relative_residual) override {
    if (!CanSolve(current_.factorized, current_.inertia, "Solve", &error_)) {
      return false;
    }
    const int n = pattern_.dimension;
    Eigen::Map<const Eigen::VectorXd> b(rhs, n);
    Eigen::Map<Eigen::VectorXd> sol(x, n);
    const Eigen::MatrixXd& v = current_.eigen.eigenvectors();
    sol = v * ((v.transpose() * b).cwiseQuotient(current_.eigen.eigenvalues()));
    if (relative_residual != nullptr) {
      Eigen::VectorXd ax(n);
      pattern_.Multiply(current_.slots.data(), x, ax.data());
      const double norm_a =
          n > 0 ? current_.eigen.eigenvalues().cwiseAbs().maxCoeff() : 0.0;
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
    if (!CanSolve(current_.factorized, current_.inertia, "InverseGram",
                  &error_)) {
      return false;
    }
    const int n = pattern_.dimension;
    const int k = columns.size();
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, k);
    for (int c = 0; c < k; ++c) {
      for (const auto& [index, v] : columns[c]) b(index, c) += v;
    }
    const Eigen::MatrixXd y = current_.eigen.eigenvectors().transpose() * b;
    const Eigen::MatrixXd g =
        y.transpose() *
        current_.eigen.eigenvalues().cwiseInverse().asDiagonal() * y;
    gram->assign(g.data(), g.data() + g.size());
    return true;
  }

  int dimension() const override { return pattern_.dimension; }
  const std::string& error() const override { return error_; }

 private:
  // The eigendecomposition and inertia of the matrix in current_.slots.
  bool Decompose() {
    current_.factorized = false;
    const int n = pattern_.dimension;
    const std::vector<double>& slots = current_.slots;
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (int j = 0; j < n; ++j) {
      for (int s = pattern_.col_start[j]; s < pattern_.col_start[j + 1]; ++s) {
        a(pattern_.row_index[s], j) = slots[s];
        a(j, pattern_.row_index[s]) = slots[s];
      }
    }
    if (!a.allFinite()) {
      error_ = "non-finite matrix entry";
      return false;
    }
    current_.eigen.compute(a);
    if (current_.eigen.info() != Eigen::Success) {
      error_ = "eigendecomposition failed";
      return false;
    }
    const Eigen::VectorXd& lambda = current_.eigen.eigenvalues();
    const double scale = n > 0 ? lambda.cwiseAbs().maxCoeff() : 0.0;
    current_.threshold = 1e-13 * std::max(scale, 1e-300);
    current_.inertia = Inertia();
    for (int i = 0; i < n; ++i) {
      if (lambda[i] > current_.threshold) {
        ++current_.inertia.positive;
      } else if (lambda[i] < -current_.threshold) {
        ++current_.inertia.negative;
      } else {
        ++current_.inertia.zero;
      }
    }
    current_.factorized = true;
    return true;
  }

  SymmetricPattern pattern_;
  // One factorization: the matrix, its eigendecomposition and inertia.
  struct Factorization {
    std::vector<double> slots;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen;
    Inertia inertia;
    double threshold = 0.0;
    bool factorized = false;
  };
  Factorization current_, previous_;  // the last and the one before
  std::vector<double> matrix_slots_;  // the last Factorize's matrix
  bool has_matrix_ = false;
  bool analyzed_ = false;
  std::string error_;
};

}  // namespace

std::unique_ptr<KktSolver> CreateDenseKktSolver() {
  return std::make_unique<DenseKktSolver>();
}

}  // namespace walkopt
