#include "sqp_hessian.h"

#include <algorithm>
#include <cmath>

namespace walkopt {
namespace {

constexpr double kPowellDamping = 0.2;  // damp when s'r < 0.2 s'Bs
constexpr double kMinDiagonal = 1e-8;
constexpr double kMaxDiagonal = 1e8;

double Dot(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) sum += a[i] * b[i];
  return sum;
}

}  // namespace

void SqpHessian::Initialize(Kind kind, int n,
                            const std::vector<int>& exact_rows,
                            const std::vector<int>& exact_cols) {
  kind_ = kind;
  n_ = n;
  rows_.clear();
  cols_.clear();
  switch (kind) {
    case Kind::kExact:
      rows_ = exact_rows;
      cols_ = exact_cols;
      break;
    case Kind::kDenseBfgs:
      for (int j = 0; j < n; ++j) {
        for (int i = j; i < n; ++i) {
          rows_.push_back(i);
          cols_.push_back(j);
        }
      }
      break;
    case Kind::kDiagonalBfgs:
      for (int j = 0; j < n; ++j) {
        rows_.push_back(j);
        cols_.push_back(j);
      }
      break;
  }
  values_.assign(rows_.size(), 0.0);
  Reset();
}

void SqpHessian::Reset() {
  first_update_ = true;
  if (kind_ == Kind::kDenseBfgs) {
    dense_.assign(static_cast<size_t>(n_) * n_, 0.0);
    for (int j = 0; j < n_; ++j) dense_[static_cast<size_t>(j) * n_ + j] = 1.0;
  } else if (kind_ == Kind::kDiagonalBfgs) {
    diagonal_.assign(n_, 1.0);
  }
  WriteValues();
}

void SqpHessian::WriteValues() {
  if (kind_ == Kind::kDenseBfgs) {
    size_t k = 0;
    for (int j = 0; j < n_; ++j) {
      for (int i = j; i < n_; ++i) {
        values_[k++] = dense_[static_cast<size_t>(j) * n_ + i];
      }
    }
  } else if (kind_ == Kind::kDiagonalBfgs) {
    values_ = diagonal_;
  }
}

bool SqpHessian::Update(const std::vector<double>& s,
                        const std::vector<double>& r_in) {
  if (kind_ == Kind::kExact) return false;
  const double ss = Dot(s, s);
  if (!(ss > 1e-300)) return false;
  std::vector<double> bs(n_, 0.0);
  if (kind_ == Kind::kDenseBfgs) {
    for (int j = 0; j < n_; ++j) {
      const double* column = &dense_[static_cast<size_t>(j) * n_];
      for (int i = 0; i < n_; ++i) bs[i] += column[i] * s[j];
    }
  } else {
    for (int i = 0; i < n_; ++i) bs[i] = diagonal_[i] * s[i];
  }
  double sbs = Dot(s, bs);
  std::vector<double> r = r_in;
  double sr = Dot(s, r);
  if (first_update_ && sr > 0.0) {
    // Shanno-Phua: scale the initial identity to the observed curvature.
    const double scale = std::min(std::max(Dot(r, r) / sr, 1e-6), 1e6);
    for (double& v : dense_) v *= scale;
    for (double& v : diagonal_) v *= scale;
    for (double& v : bs) v *= scale;
    sbs *= scale;
  }
  first_update_ = false;
  if (sr < kPowellDamping * sbs) {
    const double theta = (1.0 - kPowellDamping) * sbs / (sbs - sr);
    for (int i = 0; i < n_; ++i) r[i] = theta * r[i] + (1.0 - theta) * bs[i];
    sr = Dot(s, r);
  }
  if (!(sr > 0.0) || !(sbs > 0.0)) return false;
  if (kind_ == Kind::kDenseBfgs) {
    for (int j = 0; j < n_; ++j) {
      double* column = &dense_[static_cast<size_t>(j) * n_];
      for (int i = 0; i < n_; ++i) {
        column[i] += r[i] * r[j] / sr - bs[i] * bs[j] / sbs;
      }
    }
  } else {
    for (int i = 0; i < n_; ++i) {
      diagonal_[i] = std::min(
          std::max(diagonal_[i] + r[i] * r[i] / sr - bs[i] * bs[i] / sbs,
                   kMinDiagonal),
          kMaxDiagonal);
    }
  }
  WriteValues();
  return true;
}

}  // namespace walkopt
