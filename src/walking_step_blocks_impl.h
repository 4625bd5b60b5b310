// The definition of AddNodeBlock, included by the one translation unit per
// block size that instantiates it.
#ifndef WALKOPT_WALKING_STEP_BLOCKS_IMPL_H_
#define WALKOPT_WALKING_STEP_BLOCKS_IMPL_H_

#include "walking_step_blocks.h"

namespace walkopt {
namespace walking {

template <int kNodeInputs>
int AddNodeBlock(const BlockRequest& r, AutoDiffNlp* nlp) {
  constexpr int kState = NodeStateSize(kNodeInputs);
  StateBlockOptions block;
  block.family = r.family;
  block.inputs = r.inputs;
  block.state_map = NodeStateMap(r.node, kNodeInputs, kState);
  block.lower = r.lower;
  block.upper = r.upper;
  block.adds_objective = r.kind != BlockKind::kTipPlacement;
  switch (r.kind) {
    case BlockKind::kFirstNode: {
      using F = WithTorqueCost<FirstNodeConstraints>;
      return nlp->AddStateBlock<kNodeInputs, kState, F::kNumOutputs>(block,
                                                                     F{r.node});
    }
    case BlockKind::kInteriorNode: {
      using F = WithTorqueCost<InteriorNodeConstraints>;
      return nlp->AddStateBlock<kNodeInputs, kState, F::kNumOutputs>(block,
                                                                     F{r.node});
    }
    case BlockKind::kLastNode: {
      using F = WithTorqueCost<LastNodeConstraints>;
      return nlp->AddStateBlock<kNodeInputs, kState, F::kNumOutputs>(block,
                                                                     F{r.node});
    }
    case BlockKind::kTipPlacement:
      return nlp->AddStateBlock<kNodeInputs, kState, TipPlacement::kNumOutputs>(
          block, TipPlacement{r.node, r.sign});
  }
  return -1;
}

}  // namespace walking
}  // namespace walkopt

#endif  // WALKOPT_WALKING_STEP_BLOCKS_IMPL_H_
