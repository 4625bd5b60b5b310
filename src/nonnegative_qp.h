// walkopt (internal): min 1/2 x'Qx + q'x subject to x >= 0, Q symmetric
// positive definite and small (dense): the QP shortcut's block solve of
// the rows its repairs cycle on (sqp_qp_solver.h).
#ifndef WALKOPT_NONNEGATIVE_QP_H_
#define WALKOPT_NONNEGATIVE_QP_H_

#include <Eigen/Core>

namespace walkopt {

// Lawson and Hanson's active-set method, on the quadratic instead of a
// least-squares objective: each pass frees the variable of the largest
// descent and steps back onto x >= 0 where the free set's minimizer
// leaves it, so the objective falls and the method ends after finitely
// many passes.
Eigen::VectorXd MinimizeOverNonnegative(const Eigen::MatrixXd& q_matrix,
                                        const Eigen::VectorXd& q);

}  // namespace walkopt

#endif  // WALKOPT_NONNEGATIVE_QP_H_
