// walkopt (internal): adds the wall time of a scope to a running total, for
// the time split of SolverSummary (evaluation, linear algebra, other).
#ifndef WALKOPT_SCOPED_TIMER_H_
#define WALKOPT_SCOPED_TIMER_H_

#include <chrono>

namespace walkopt {

class ScopedTimer {
 public:
  explicit ScopedTimer(double* seconds)
      : seconds_(seconds), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    *seconds_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
            .count();
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double* seconds_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace walkopt

#endif  // WALKOPT_SCOPED_TIMER_H_
