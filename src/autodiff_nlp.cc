#include "walkopt/autodiff_nlp.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "number_format.h"

namespace walkopt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void CheckBounds(const std::string& what, int index, double lower,
                 double upper) {
  if (std::isnan(lower) || std::isnan(upper) || lower > upper ||
      lower == kInf || upper == -kInf) {
    throw std::invalid_argument(
        what + ": bounds of entry " + std::to_string(index) + " are [" +
        FormatDouble(lower) + ", " + FormatDouble(upper) +
        "]; they must satisfy lower <= upper, lower < +inf, upper > -inf");
  }
}

// A Hessian entry (row >= col) as one sortable key.
inline int64_t HessianKey(int row, int col, int n) {
  return static_cast<int64_t>(row) * n + col;
}

}  // namespace

AutoDiffNlp::AutoDiffNlp() = default;
AutoDiffNlp::~AutoDiffNlp() = default;

// ---- Building ---------------------------------------------------------------

int AutoDiffNlp::AddVariables(int count, double lower, double upper,
                              double start, const std::string& name) {
  if (count <= 0) {
    throw std::invalid_argument("AutoDiffNlp::AddVariables(\"" + name +
                                "\"): count must be positive, got " +
                                std::to_string(count));
  }
  const size_t n = static_cast<size_t>(count);
  return AddVariables(std::vector<double>(n, lower),
                      std::vector<double>(n, upper),
                      std::vector<double>(n, start), name);
}

int AutoDiffNlp::AddVariables(const std::vector<double>& lower,
                              const std::vector<double>& upper,
                              const std::vector<double>& start,
                              const std::string& name) {
  const std::string what = "AutoDiffNlp::AddVariables(\"" + name + "\")";
  CheckNotFinalized(what.c_str());
  if (lower.empty() || lower.size() != upper.size() ||
      lower.size() != start.size()) {
    throw std::invalid_argument(
        what +
        ": lower, upper and start must have the same, positive size; "
        "got " +
        std::to_string(lower.size()) + ", " + std::to_string(upper.size()) +
        ", " + std::to_string(start.size()));
  }
  for (size_t k = 0; k < lower.size(); ++k) {
    CheckBounds(what, static_cast<int>(k), lower[k], upper[k]);
    if (!std::isfinite(start[k])) {
      throw std::invalid_argument(what + ": start of entry " +
                                  std::to_string(k) + " is not finite");
    }
  }
  VariableSet set;
  set.first = num_variables();
  set.count = static_cast<int>(lower.size());
  set.name = name;
  variable_sets_.push_back(set);
  x_lower_.insert(x_lower_.end(), lower.begin(), lower.end());
  x_upper_.insert(x_upper_.end(), upper.begin(), upper.end());
  x_start_.insert(x_start_.end(), start.begin(), start.end());
  return set.first;
}

void AutoDiffNlp::SetStartingPoint(int index, double value) {
  const std::string what = "AutoDiffNlp::SetStartingPoint";
  if (index < 0 || index >= num_variables()) {
    throw std::invalid_argument(what + ": index " + std::to_string(index) +
                                " out of range [0, " +
                                std::to_string(num_variables()) + ")");
  }
  if (!std::isfinite(value)) {
    throw std::invalid_argument(what + ": the value of variable " +
                                std::to_string(index) + " is not finite");
  }
  x_start_[index] = value;
}

void AutoDiffNlp::SetVariableBounds(int index, double lower, double upper) {
  const std::string what = "AutoDiffNlp::SetVariableBounds";
  if (index < 0 || index >= num_variables()) {
    throw std::invalid_argument(what + ": index " + std::to_string(index) +
                                " out of range [0, " +
                                std::to_string(num_variables()) + ")");
  }
  CheckBounds(what, index, lower, upper);
  x_lower_[index] = lower;
  x_upper_[index] = upper;
}

void AutoDiffNlp::SetConstraintFamily(int row, const std::string& family) {
  if (row < 0 || row >= num_constraints()) {
    throw std::invalid_argument("AutoDiffNlp::SetConstraintFamily: row " +
                                std::to_string(row) + " out of range [0, " +
                                std::to_string(num_constraints()) + ")");
  }
  row_family_[row] = FamilyIndex(family);
}

int AutoDiffNlp::FamilyIndex(const std::string& family) {
  const auto it = std::find(families_.begin(), families_.end(), family);
  if (it != families_.end()) return static_cast<int>(it - families_.begin());
  families_.push_back(family);
  return static_cast<int>(families_.size()) - 1;
}

void AutoDiffNlp::CheckNotFinalized(const char* what) const {
  if (finalized_) {
    throw std::logic_error(std::string(what) +
                           ": the NLP is finalized (its sparsity pattern is "
                           "fixed); add every variable and block first");
  }
}

void AutoDiffNlp::CheckInputs(const std::string& what,
                              const internal::AutoDiffBlock& f,
                              const std::vector<int>& inputs) const {
  if (static_cast<int>(inputs.size()) != f.num_inputs()) {
    throw std::invalid_argument(what + ": " + std::to_string(inputs.size()) +
                                " input indices given for kNumInputs = " +
                                std::to_string(f.num_inputs()));
  }
  for (size_t k = 0; k < inputs.size(); ++k) {
    if (inputs[k] < 0 || inputs[k] >= num_variables()) {
      throw std::invalid_argument(what + ": input " + std::to_string(k) +
                                  " is variable " + std::to_string(inputs[k]) +
                                  ", out of range [0, " +
                                  std::to_string(num_variables()) + ")");
    }
  }
  const std::string linearity = f.linearity_error();
  if (!linearity.empty()) {
    throw std::invalid_argument(what + ": declared linear, but " + linearity);
  }
}

int AutoDiffNlp::AddBlock(const char* method, const std::string& family,
                          std::unique_ptr<internal::AutoDiffBlock> function,
                          std::vector<int> inputs, std::vector<double> lower,
                          std::vector<double> upper, bool has_objective) {
  const std::string what =
      std::string("AutoDiffNlp::") + method + "(\"" + family + "\")";
  CheckNotFinalized(what.c_str());
  CheckInputs(what, *function, inputs);
  // The objective term, when there is one, is the last output.
  const int m = function->num_outputs() - (has_objective ? 1 : 0);
  if (static_cast<int>(lower.size()) != m ||
      static_cast<int>(upper.size()) != m) {
    throw std::invalid_argument(
        what + ": lower and upper need " + std::to_string(m) +
        " entries, one per constraint row (" +
        (has_objective ? "kNumOutputs - 1: the last output is the objective"
                       : "kNumOutputs") +
        "), got " + std::to_string(lower.size()) + " and " +
        std::to_string(upper.size()));
  }
  for (int r = 0; r < m; ++r) CheckBounds(what, r, lower[r], upper[r]);

  const int family_index = FamilyIndex(family);

  Block block;
  block.linear = function->is_linear();
  block.function = std::move(function);
  block.inputs = std::move(inputs);
  block.first_row = num_constraints();
  block.num_rows = m;
  block.has_objective = has_objective;
  c_lower_.insert(c_lower_.end(), lower.begin(), lower.end());
  c_upper_.insert(c_upper_.end(), upper.begin(), upper.end());
  row_family_.insert(row_family_.end(), m, family_index);
  blocks_.push_back(std::move(block));
  return blocks_.back().first_row;
}

void AutoDiffNlp::CheckStateOptions(const StateBlockOptions& options,
                                    int num_inputs, int num_state,
                                    int num_outputs, int num_curved) const {
  const std::string what =
      "AutoDiffNlp::AddStateBlock(\"" + options.family + "\")";
  CheckNotFinalized(what.c_str());
  auto fail = [&what](const std::string& message) {
    throw std::invalid_argument(what + ": " + message);
  };
  const size_t size = static_cast<size_t>(num_inputs) * num_state;
  if (options.state_map.size() != size) {
    fail("state_map needs kNumState x kNumInputs = " + std::to_string(size) +
         " entries, got " + std::to_string(options.state_map.size()));
  }
  for (double a : options.state_map) {
    if (!std::isfinite(a)) fail("state_map is not finite");
  }
  const int residuals = options.objective_residuals;
  if (residuals < 0 || residuals > num_outputs ||
      (residuals > 0 && !options.adds_objective)) {
    fail(
        "objective_residuals must be 0, or between 1 and kNumOutputs with "
        "adds_objective; got " +
        std::to_string(residuals));
  }
  const std::vector<int>& curved = options.curved_states;
  if (curved.empty() && num_curved != num_state) {
    fail("curved_states is empty (all states) but kNumCurved = " +
         std::to_string(num_curved) +
         " < kNumState = " + std::to_string(num_state));
  }
  if (static_cast<int>(curved.size()) > num_curved) {
    fail("curved_states has " + std::to_string(curved.size()) +
         " states, more than kNumCurved = " + std::to_string(num_curved));
  }
  std::vector<char> seen(num_state, 0);
  for (int s : curved) {
    if (s < 0 || s >= num_state) {
      fail("curved state " + std::to_string(s) + " is out of range [0, " +
           std::to_string(num_state) + ")");
    }
    if (seen[s]++) fail("curved state " + std::to_string(s) + " is repeated");
  }
}

void AutoDiffNlp::AddTerm(std::unique_ptr<internal::AutoDiffBlock> function,
                          std::vector<int> inputs) {
  const std::string what = "AutoDiffNlp::AddObjectiveTerm";
  CheckNotFinalized(what.c_str());
  CheckInputs(what, *function, inputs);
  Block block;
  block.linear = function->is_linear();
  block.function = std::move(function);
  block.inputs = std::move(inputs);
  terms_.push_back(std::move(block));
}

int AutoDiffNlp::AddResidual(std::unique_ptr<internal::AutoDiffBlock> function,
                             std::vector<int> inputs) {
  const std::string what = "AutoDiffNlp::AddResidualTerm";
  CheckNotFinalized(what.c_str());
  CheckInputs(what, *function, inputs);
  Block block;
  block.function = std::move(function);
  block.inputs = std::move(inputs);
  block.first_row = num_residuals_;
  block.num_rows = block.function->num_outputs();
  num_residuals_ += block.num_rows;
  residuals_.push_back(std::move(block));
  return residuals_.back().first_row;
}

// ---- Finalize: patterns built once --------------------------------------

void AutoDiffNlp::EnsureFinalized() const {
  if (finalized_) return;
  BuildJacobianPattern();
  BuildResidualPattern();
  BuildHessianPattern();
  SizeScratch();
  finalized_ = true;
}

void AutoDiffNlp::LayOutRowBlocks(const std::vector<Block>& blocks,
                                  std::vector<BlockLayout>* layouts,
                                  std::vector<int>* rows,
                                  std::vector<int>* cols) {
  layouts->assign(blocks.size(), BlockLayout());
  for (size_t b = 0; b < blocks.size(); ++b) {
    const Block& block = blocks[b];
    BlockLayout& layout = (*layouts)[b];
    // Repeated inputs share one column: the first occurrence's.
    std::vector<int> unique_inputs;
    layout.unique_position.resize(block.inputs.size());
    for (size_t k = 0; k < block.inputs.size(); ++k) {
      auto it = std::find(unique_inputs.begin(), unique_inputs.end(),
                          block.inputs[k]);
      layout.unique_position[k] = static_cast<int>(it - unique_inputs.begin());
      if (it == unique_inputs.end()) unique_inputs.push_back(block.inputs[k]);
    }
    layout.num_unique_inputs = static_cast<int>(unique_inputs.size());
    layout.jacobian_offset = static_cast<int>(rows->size());
    for (int r = 0; r < block.num_rows; ++r) {
      for (int column : unique_inputs) {
        rows->push_back(block.first_row + r);
        cols->push_back(column);
      }
    }
  }
}

void AutoDiffNlp::BuildJacobianPattern() const {
  term_layouts_.assign(terms_.size(), BlockLayout());
  LayOutRowBlocks(blocks_, &block_layouts_, &jacobian_rows_, &jacobian_cols_);
}

void AutoDiffNlp::BuildResidualPattern() const {
  LayOutRowBlocks(residuals_, &residual_layouts_, &residual_rows_,
                  &residual_cols_);
}

void AutoDiffNlp::BuildHessianPattern() const {
  const int n = num_variables();
  // Every (row >= col) pair any block touches, then merged across blocks.
  // A linear block's pairs are kept although they stay zero: the pattern,
  // and with it the KKT matrix's ordering and rounding, is then the same
  // as for an ordinary block, so solvers take exactly the same steps.
  auto for_each_pair = [](const Block& block, auto&& visit) {
    const std::vector<int>& u = block.inputs;
    for (size_t i = 0; i < u.size(); ++i) {
      for (size_t j = 0; j <= i; ++j) {
        visit(std::max(u[i], u[j]), std::min(u[i], u[j]));
      }
    }
  };
  std::vector<int64_t> keys;
  auto collect = [&](const Block& block) {
    for_each_pair(block, [&](int row, int col) {
      keys.push_back(HessianKey(row, col, n));
    });
  };
  for (const Block& block : blocks_) collect(block);
  for (const Block& block : terms_) collect(block);
  for (const Block& block : residuals_) collect(block);
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());

  hessian_rows_.resize(keys.size());
  hessian_cols_.resize(keys.size());
  for (size_t s = 0; s < keys.size(); ++s) {
    hessian_rows_[s] = static_cast<int>(keys[s] / n);
    hessian_cols_[s] = static_cast<int>(keys[s] % n);
  }

  auto assign_slots = [&](const Block& block, BlockLayout* layout) {
    layout->hessian_slots.clear();
    for_each_pair(block, [&](int row, int col) {
      const int64_t key = HessianKey(row, col, n);
      const auto it = std::lower_bound(keys.begin(), keys.end(), key);
      layout->hessian_slots.push_back(static_cast<int>(it - keys.begin()));
    });
  };
  for (size_t b = 0; b < blocks_.size(); ++b) {
    assign_slots(blocks_[b], &block_layouts_[b]);
  }
  for (size_t t = 0; t < terms_.size(); ++t) {
    assign_slots(terms_[t], &term_layouts_[t]);
  }
  for (size_t t = 0; t < residuals_.size(); ++t) {
    assign_slots(residuals_[t], &residual_layouts_[t]);
  }
}

void AutoDiffNlp::SizeScratch() const {
  size_t max_inputs = 1, max_outputs = 1;
  auto grow = [&](const Block& block) {
    max_inputs = std::max(max_inputs, block.inputs.size());
    max_outputs = std::max(max_outputs,
                           static_cast<size_t>(block.function->num_outputs()));
  };
  for (const Block& block : blocks_) grow(block);
  for (const Block& block : terms_) grow(block);
  for (const Block& block : residuals_) grow(block);
  local_inputs_.assign(max_inputs, 0.0);
  local_outputs_.assign(max_outputs, 0.0);
  local_weights_.assign(max_outputs, 0.0);
  local_jacobian_.assign(max_inputs * max_outputs, 0.0);
  local_hessian_.assign(max_inputs * (max_inputs + 1) / 2, 0.0);
}

// ---- Nlp: sizes, bounds, structure ------------------------------------------

void AutoDiffNlp::GetBounds(double* x_lower, double* x_upper, double* c_lower,
                            double* c_upper) const {
  std::copy(x_lower_.begin(), x_lower_.end(), x_lower);
  std::copy(x_upper_.begin(), x_upper_.end(), x_upper);
  std::copy(c_lower_.begin(), c_lower_.end(), c_lower);
  std::copy(c_upper_.begin(), c_upper_.end(), c_upper);
}

void AutoDiffNlp::GetStartingPoint(double* x) const {
  std::copy(x_start_.begin(), x_start_.end(), x);
}

int AutoDiffNlp::num_jacobian_nonzeros() const {
  EnsureFinalized();
  return static_cast<int>(jacobian_rows_.size());
}

void AutoDiffNlp::GetJacobianStructure(int* rows, int* cols) const {
  EnsureFinalized();
  std::copy(jacobian_rows_.begin(), jacobian_rows_.end(), rows);
  std::copy(jacobian_cols_.begin(), jacobian_cols_.end(), cols);
}

int AutoDiffNlp::num_hessian_nonzeros() const {
  EnsureFinalized();
  return static_cast<int>(hessian_rows_.size());
}

void AutoDiffNlp::GetHessianStructure(int* rows, int* cols) const {
  EnsureFinalized();
  std::copy(hessian_rows_.begin(), hessian_rows_.end(), rows);
  std::copy(hessian_cols_.begin(), hessian_cols_.end(), cols);
}

int AutoDiffNlp::num_residual_jacobian_nonzeros() const {
  EnsureFinalized();
  return static_cast<int>(residual_rows_.size());
}

void AutoDiffNlp::GetResidualJacobianStructure(int* rows, int* cols) const {
  EnsureFinalized();
  std::copy(residual_rows_.begin(), residual_rows_.end(), rows);
  std::copy(residual_cols_.begin(), residual_cols_.end(), cols);
}

bool AutoDiffNlp::has_residuals() const {
  return !residuals_.empty() && terms_.empty() &&
         std::none_of(blocks_.begin(), blocks_.end(),
                      [](const Block& block) { return block.has_objective; });
}

std::string AutoDiffNlp::constraint_family(int i) const {
  if (i < 0 || i >= num_constraints()) return "c";
  return families_[row_family_[i]];
}

std::string AutoDiffNlp::variable_name(int j) const {
  if (j < 0 || j >= num_variables()) return "x";
  // Sets are contiguous and in index order.
  auto it = std::upper_bound(
      variable_sets_.begin(), variable_sets_.end(), j,
      [](int index, const VariableSet& set) { return index < set.first; });
  const VariableSet& set = *(it - 1);
  if (set.count == 1) return set.name;
  return set.name + "[" + std::to_string(j - set.first) + "]";
}

// ---- Nlp: evaluation
// ---------------------------------------------------------

bool AutoDiffNlp::Cached(const Cache& cache, const double* x) const {
  return cache.valid &&
         std::memcmp(cache.x.data(), x, cache.x.size() * sizeof(double)) == 0;
}

void AutoDiffNlp::Store(Cache* cache, const double* x, const double* values,
                        int count) {
  cache->x.assign(x, x + num_variables());
  cache->values.assign(values, values + count);
  cache->valid = true;
}

const double* AutoDiffNlp::Gather(const Block& block, const double* x) {
  for (size_t k = 0; k < block.inputs.size(); ++k) {
    local_inputs_[k] = x[block.inputs[k]];
  }
  return local_inputs_.data();
}

bool AutoDiffNlp::ComputeObjective(const double* x, double* f) {
  double sum = 0.0;
  for (const Block& term : terms_) {
    if (!term.function->Evaluate(Gather(term, x), local_outputs_.data())) {
      return false;
    }
    sum += local_outputs_[0];
  }
  for (const Block& block : blocks_) {
    if (!block.has_objective) continue;
    if (!block.function->Evaluate(Gather(block, x), local_outputs_.data())) {
      return false;
    }
    sum += local_outputs_[block.num_rows];
  }
  if (!AddResidualObjective(x, &sum, nullptr)) return false;
  *f = sum;
  return std::isfinite(sum);
}

bool AutoDiffNlp::AddResidualObjective(const double* x, double* f,
                                       double* gradient) {
  for (const Block& term : residuals_) {
    const int m = term.function->num_outputs();
    const int num_inputs = static_cast<int>(term.inputs.size());
    const double* u = Gather(term, x);
    const bool ok = gradient == nullptr
                        ? term.function->Evaluate(u, local_outputs_.data())
                        : term.function->EvaluateJacobian(
                              u, local_outputs_.data(), local_jacobian_.data());
    if (!ok) return false;
    for (int r = 0; r < m; ++r) {
      const double residual = local_outputs_[r];
      *f += 0.5 * residual * residual;
      if (gradient == nullptr) continue;
      const double* row = local_jacobian_.data() + r * num_inputs;
      for (int k = 0; k < num_inputs; ++k) {
        gradient[term.inputs[k]] += row[k] * residual;
      }
    }
  }
  return true;
}

bool AutoDiffNlp::ComputeObjectiveAndGradient(const double* x, double* f,
                                              double* gradient) {
  std::fill(gradient, gradient + num_variables(), 0.0);
  double sum = 0.0;
  for (const Block& term : terms_) {
    if (!term.function->EvaluateJacobian(Gather(term, x), local_outputs_.data(),
                                         local_jacobian_.data())) {
      return false;
    }
    sum += local_outputs_[0];
    for (size_t k = 0; k < term.inputs.size(); ++k) {
      gradient[term.inputs[k]] += local_jacobian_[k];
    }
  }
  for (const Block& block : blocks_) {
    if (!block.has_objective) continue;
    if (!block.function->EvaluateJacobian(
            Gather(block, x), local_outputs_.data(), local_jacobian_.data())) {
      return false;
    }
    const size_t num_inputs = block.inputs.size();
    sum += local_outputs_[block.num_rows];
    const double* row = local_jacobian_.data() + block.num_rows * num_inputs;
    for (size_t k = 0; k < num_inputs; ++k) {
      gradient[block.inputs[k]] += row[k];
    }
  }
  if (!AddResidualObjective(x, &sum, gradient)) return false;
  *f = sum;
  return std::isfinite(sum);
}

bool AutoDiffNlp::ComputeConstraints(const double* x, double* c) {
  for (const Block& block : blocks_) {
    // A block with an objective term writes one output past its rows.
    double* out =
        block.has_objective ? local_outputs_.data() : c + block.first_row;
    if (!block.function->Evaluate(Gather(block, x), out)) return false;
    if (block.has_objective) {
      std::copy(out, out + block.num_rows, c + block.first_row);
    }
  }
  return true;
}

bool AutoDiffNlp::ComputeConstraintsAndJacobian(const double* x, double* c,
                                                double* values) {
  std::fill(values, values + jacobian_rows_.size(), 0.0);
  for (size_t b = 0; b < blocks_.size(); ++b) {
    const Block& block = blocks_[b];
    const BlockLayout& layout = block_layouts_[b];
    double* out =
        block.has_objective ? local_outputs_.data() : c + block.first_row;
    if (!block.function->EvaluateJacobian(Gather(block, x), out,
                                          local_jacobian_.data())) {
      return false;
    }
    if (block.has_objective) {
      std::copy(out, out + block.num_rows, c + block.first_row);
    }
    ScatterJacobian(block, layout, values);
  }
  return true;
}

void AutoDiffNlp::ScatterJacobian(const Block& block, const BlockLayout& layout,
                                  double* values) const {
  const int num_inputs = static_cast<int>(block.inputs.size());
  for (int r = 0; r < block.num_rows; ++r) {
    double* row =
        values + layout.jacobian_offset + r * layout.num_unique_inputs;
    const double* local_row = local_jacobian_.data() + r * num_inputs;
    for (int k = 0; k < num_inputs; ++k) {
      row[layout.unique_position[k]] += local_row[k];
    }
  }
}

bool AutoDiffNlp::EvalObjective(const double* x, double* f) {
  EnsureFinalized();
  if (Cached(objective_cache_, x)) {
    *f = objective_cache_.values[0];
    return true;
  }
  objective_cache_.valid = false;
  if (!ComputeObjective(x, f)) return false;
  Store(&objective_cache_, x, f, 1);
  return true;
}

bool AutoDiffNlp::EvalGradient(const double* x, double* gradient) {
  EnsureFinalized();
  const int n = num_variables();
  if (Cached(gradient_cache_, x)) {
    std::copy(gradient_cache_.values.begin(), gradient_cache_.values.end(),
              gradient);
    return true;
  }
  gradient_cache_.valid = false;
  double f = 0.0;
  if (!ComputeObjectiveAndGradient(x, &f, gradient)) return false;
  Store(&gradient_cache_, x, gradient, n);
  Store(&objective_cache_, x, &f, 1);
  return true;
}

bool AutoDiffNlp::EvalConstraints(const double* x, double* c) {
  EnsureFinalized();
  if (Cached(constraint_cache_, x)) {
    std::copy(constraint_cache_.values.begin(), constraint_cache_.values.end(),
              c);
    return true;
  }
  constraint_cache_.valid = false;
  if (!ComputeConstraints(x, c)) return false;
  Store(&constraint_cache_, x, c, num_constraints());
  return true;
}

bool AutoDiffNlp::EvalJacobian(const double* x, double* values) {
  EnsureFinalized();
  const int nonzeros = static_cast<int>(jacobian_rows_.size());
  if (Cached(jacobian_cache_, x)) {
    std::copy(jacobian_cache_.values.begin(), jacobian_cache_.values.end(),
              values);
    return true;
  }
  jacobian_cache_.valid = false;
  constraint_cache_.valid = false;
  constraint_cache_.values.resize(num_constraints());
  if (!ComputeConstraintsAndJacobian(x, constraint_cache_.values.data(),
                                     values)) {
    return false;
  }
  constraint_cache_.x.assign(x, x + num_variables());
  constraint_cache_.valid = true;
  Store(&jacobian_cache_, x, values, nonzeros);
  return true;
}

bool AutoDiffNlp::EvalResiduals(const double* x, double* residuals) {
  EnsureFinalized();
  if (Cached(residual_cache_, x)) {
    std::copy(residual_cache_.values.begin(), residual_cache_.values.end(),
              residuals);
    return true;
  }
  residual_cache_.valid = false;
  for (const Block& term : residuals_) {
    if (!term.function->Evaluate(Gather(term, x), residuals + term.first_row)) {
      return false;
    }
  }
  Store(&residual_cache_, x, residuals, num_residuals_);
  return true;
}

bool AutoDiffNlp::EvalResidualJacobian(const double* x, double* values) {
  EnsureFinalized();
  const int nonzeros = static_cast<int>(residual_rows_.size());
  if (Cached(residual_jacobian_cache_, x)) {
    std::copy(residual_jacobian_cache_.values.begin(),
              residual_jacobian_cache_.values.end(), values);
    return true;
  }
  residual_jacobian_cache_.valid = false;
  residual_cache_.valid = false;
  residual_cache_.values.resize(num_residuals_);
  std::fill(values, values + nonzeros, 0.0);
  for (size_t t = 0; t < residuals_.size(); ++t) {
    const Block& term = residuals_[t];
    if (!term.function->EvaluateJacobian(
            Gather(term, x), residual_cache_.values.data() + term.first_row,
            local_jacobian_.data())) {
      return false;
    }
    ScatterJacobian(term, residual_layouts_[t], values);
  }
  residual_cache_.x.assign(x, x + num_variables());
  residual_cache_.valid = true;
  Store(&residual_jacobian_cache_, x, values, nonzeros);
  return true;
}

// Adds one block's packed lower triangle (local_hessian_); an input repeated
// at local positions i != j is the same variable, so its mixed entry H_ij
// counts twice on that variable's diagonal (H_ij and H_ji).
void AutoDiffNlp::ScatterHessian(const Block& block, const BlockLayout& layout,
                                 double* values) const {
  const std::vector<int>& u = block.inputs;
  int p = 0;
  for (size_t i = 0; i < u.size(); ++i) {
    for (size_t j = 0; j <= i; ++j, ++p) {
      const double h = local_hessian_[p];
      values[layout.hessian_slots[p]] += (i != j && u[i] == u[j]) ? 2.0 * h : h;
    }
  }
}

// Hessian of 1/2 r'r over one term's inputs: J'J + sum_k r_k Hess r_k, the
// second part from the nested Jets with weights r_k (skipped where r = 0).
bool AutoDiffNlp::AddResidualHessian(const double* x, double sigma,
                                     double* values) {
  for (size_t t = 0; t < residuals_.size(); ++t) {
    const Block& term = residuals_[t];
    const int m = term.function->num_outputs();
    const int num_inputs = static_cast<int>(term.inputs.size());
    const double* u = Gather(term, x);
    if (!term.function->EvaluateJacobian(u, local_outputs_.data(),
                                         local_jacobian_.data())) {
      return false;
    }
    bool curved = false;
    for (int r = 0; r < m; ++r) {
      local_weights_[r] = sigma * local_outputs_[r];
      curved = curved || local_weights_[r] != 0.0;
    }
    const int packed = num_inputs * (num_inputs + 1) / 2;
    if (curved) {
      if (!term.function->EvaluateHessian(u, local_weights_.data(),
                                          local_hessian_.data())) {
        return false;
      }
    } else {
      std::fill(local_hessian_.begin(), local_hessian_.begin() + packed, 0.0);
    }
    const double* jac = local_jacobian_.data();
    int p = 0;
    for (int i = 0; i < num_inputs; ++i) {
      for (int j = 0; j <= i; ++j, ++p) {
        double jtj = 0.0;
        for (int r = 0; r < m; ++r) {
          jtj += jac[r * num_inputs + i] * jac[r * num_inputs + j];
        }
        local_hessian_[p] += sigma * jtj;
      }
    }
    ScatterHessian(term, residual_layouts_[t], values);
  }
  return true;
}

bool AutoDiffNlp::EvalHessian(const double* x, double objective_factor,
                              const double* multipliers, double* values) {
  EnsureFinalized();
  std::fill(values, values + hessian_rows_.size(), 0.0);
  auto scatter = [&](const Block& block, const BlockLayout& layout) {
    ScatterHessian(block, layout, values);
  };
  if (objective_factor != 0.0) {
    for (size_t t = 0; t < terms_.size(); ++t) {
      if (terms_[t].linear) continue;
      if (!terms_[t].function->EvaluateHessian(
              Gather(terms_[t], x), &objective_factor, local_hessian_.data())) {
        return false;
      }
      scatter(terms_[t], term_layouts_[t]);
    }
    if (!AddResidualHessian(x, objective_factor, values)) return false;
  }
  for (size_t b = 0; b < blocks_.size(); ++b) {
    const Block& block = blocks_[b];
    if (block.linear) continue;
    const double* weights = multipliers + block.first_row;
    const int m = block.function->num_outputs();
    if (block.has_objective) {
      // The rows' multipliers, then the objective term's factor.
      std::copy(weights, weights + block.num_rows, local_weights_.begin());
      local_weights_[block.num_rows] = objective_factor;
      weights = local_weights_.data();
    }
    if (std::all_of(weights, weights + m, [](double w) { return w == 0.0; })) {
      continue;  // inactive rows: no second derivatives needed
    }
    if (!block.function->EvaluateHessian(Gather(block, x), weights,
                                         local_hessian_.data())) {
      return false;
    }
    scatter(block, block_layouts_[b]);
  }
  return true;
}

}  // namespace walkopt
