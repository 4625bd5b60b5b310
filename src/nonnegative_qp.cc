#include "nonnegative_qp.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <vector>

namespace walkopt {

Eigen::VectorXd MinimizeOverNonnegative(const Eigen::MatrixXd& q_matrix,
                                        const Eigen::VectorXd& q) {
  const int n = q.size();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<char> free_set(n, 0);
  const double tol = 1e-13 * std::max(1.0, q.lpNorm<Eigen::Infinity>());
  // A variable enters only on descent; the bound guards against rounding.
  for (int pass = 0; pass < 3 * n + 10; ++pass) {
    const Eigen::VectorXd descent = -(q_matrix * x + q);
    int enter = -1;
    for (int j = 0; j < n; ++j) {
      if (!free_set[j] && descent(j) > (enter < 0 ? tol : descent(enter))) {
        enter = j;
      }
    }
    if (enter < 0) break;
    free_set[enter] = 1;
    for (int step = 0; step <= n; ++step) {
      std::vector<int> set;
      for (int j = 0; j < n; ++j) {
        if (free_set[j]) set.push_back(j);
      }
      const Eigen::VectorXd target = q_matrix(set, set).ldlt().solve(-q(set));
      double alpha = 1.0;
      for (size_t k = 0; k < set.size(); ++k) {
        const int j = set[k];
        if (target(k) <= 0.0) {
          alpha = std::min(alpha, x(j) / (x(j) - target(k)));
        }
      }
      for (size_t k = 0; k < set.size(); ++k) {
        const int j = set[k];
        x(j) += alpha * (target(k) - x(j));
        if (alpha < 1.0 && x(j) <= 0.0) {
          x(j) = 0.0;
          free_set[j] = 0;
        }
      }
      if (alpha == 1.0) break;
    }
  }
  return x;
}

}  // namespace walkopt
