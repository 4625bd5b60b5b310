#include "sqp_log.h"

#include <cmath>
#include <cstdio>
#include <iostream>

namespace walkopt {

SqpLog::SqpLog(std::ostream* file, bool to_stdout)
    : file_(file), stdout_(to_stdout) {}

void SqpLog::Write(const std::string& text) {
  if (file_ != nullptr) *file_ << text;
  if (stdout_) std::cout << text;
}

void SqpLog::Text(const std::string& text) {
  if (enabled()) Write(text);
}

void SqpLog::Line(const IterationSummary& it) {
  if (!enabled()) return;
  if (lines_ % 10 == 0) {
    Write(
        "iter    objective    inf_pr   inf_du    compl lg(rg)    ||d||    "
        "alpha lg(rho)  ls  qp note\n");
  }
  ++lines_;
  char rg[16], d[16], alpha[16];
  if (it.regularization > 0.0) {
    std::snprintf(rg, sizeof(rg), "%6.1f", std::log10(it.regularization));
  } else {
    std::snprintf(rg, sizeof(rg), "%6s", "-");
  }
  if (it.iteration > 0) {
    std::snprintf(d, sizeof(d), "%8.2e", it.step_norm);
    std::snprintf(alpha, sizeof(alpha), "%8.2e", it.step_length);
  } else {
    std::snprintf(d, sizeof(d), "%8s", "-");
    std::snprintf(alpha, sizeof(alpha), "%8s", "-");
  }
  char line[256];
  std::snprintf(line, sizeof(line),
                "%4d %14.7e %8.2e %8.2e %8.2e %s %s %s %7.1f %3d %3d %s\n",
                it.iteration, it.objective, it.primal_infeasibility,
                it.dual_infeasibility, it.complementarity, rg, d, alpha,
                std::log10(it.penalty), it.line_search_trials,
                it.factorizations, it.note.c_str());
  Write(line);
}

}  // namespace walkopt
