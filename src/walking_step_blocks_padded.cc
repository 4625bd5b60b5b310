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
    case BlockKind::kTorqueCost:
      return 0;
  }
  return 0;
}

int NodeBlockSize(int num_links) {
  return num_links == 4 ? kBipedNodeInputs : kPaddedNodeInputs;
}

template int AddNodeBlock<kPaddedNodeInputs>(const BlockRequest&, AutoDiffNlp*);

}  // namespace walking
}  // namespace walkopt
