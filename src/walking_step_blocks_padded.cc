// AddNodeBlock for every other model, padded to PlanarModel::kMaxLinks.
#include "walking_step_blocks_impl.h"

namespace walkopt {
namespace walking {

int NumOutputs(BlockKind kind) {
  switch (kind) {
    case BlockKind::kFirstNode:
      return FirstNodeConstraints::kNumOutputs;
    case BlockKind::kInteriorNode:
      return InteriorNodeConstraints::kNumOutputs;
    case BlockKind::kLastNode:
      return LastNodeConstraints::kNumOutputs;
    case BlockKind::kTipPlacement:
      return TipPlacement::kNumOutputs;
    case BlockKind::kTipVelocity:
      return TipVelocity::kNumOutputs;
  }
  return 0;
}

std::vector<double> NodeStateMap(const NodeContext& node, int num_inputs,
                                 int num_state) {
  const int n = node.num_links();
  std::vector<double> a(static_cast<size_t>(num_state) * num_inputs, 0.0);
  auto at = [&](int state, int input) -> double& {
    return a[static_cast<size_t>(state) * num_inputs + input];
  };
  for (int j = 0; j < n; ++j) {
    for (int d = 0; d < 3; ++d) {
      for (int k = 0; k < 4; ++k) at(d * n + j, 4 * j + k) = node.weights[d][k];
    }
  }
  if (node.lambda_is_variable) {
    at(3 * n, 4 * n) = 1.0;
    at(3 * n + 1, 4 * n + 1) = 1.0;
  }
  at(3 * n + 2, 4 * n + 2) = 1.0;
  at(3 * n + 3, 4 * n + 3) = 1.0;
  return a;
}

std::vector<int> NodeCurvedStates(const NodeContext& node) {
  const int n = node.num_links();
  std::vector<int> curved;
  for (int s = 0; s < 2 * n; ++s) curved.push_back(s);
  curved.push_back(3 * n + 2);
  return curved;
}

int NodeBlockSize(int num_links) {
  return num_links == 4 ? kBipedNodeInputs : kPaddedNodeInputs;
}

template int AddNodeBlock<kPaddedNodeInputs>(const BlockRequest&, AutoDiffNlp*);

}  // namespace walking
}  // namespace walkopt
