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
  constexpr int kLinks = (kNodeInputs - 4) / 4;
  constexpr int kCurved = 2 * kLinks + 1;
  StateBlockOptions block;
  block.family = r.family;
  block.inputs = r.inputs;
  block.state_map = NodeStateMap(r.node, kNodeInputs, kState);
  block.lower = r.lower;
  block.upper = r.upper;
  if (r.kind == BlockKind::kTipPlacement) {
    return nlp->AddStateBlock<kNodeInputs, kState, TipPlacement::kNumOutputs>(
        block, TipPlacement{r.node, r.sign});
  }
  if (r.kind == BlockKind::kTipVelocity) {
    return nlp->AddStateBlock<kNodeInputs, kState, TipVelocity::kNumOutputs>(
        block, TipVelocity{r.node});
  }
  block.adds_objective = true;
  block.objective_residuals = kLinks;
  block.curved_states = NodeCurvedStates(r.node);
  switch (r.kind) {
    case BlockKind::kFirstNode: {
      using F = WithTorqueResiduals<FirstNodeConstraints, kLinks>;
      return nlp->AddStateBlock<kNodeInputs, kState, F::kNumOutputs, kCurved>(
          block, F{r.node});
    }
    case BlockKind::kInteriorNode: {
      using F = WithTorqueResiduals<InteriorNodeConstraints, kLinks>;
      return nlp->AddStateBlock<kNodeInputs, kState, F::kNumOutputs, kCurved>(
          block, F{r.node});
    }
    case BlockKind::kLastNode: {
      using F = WithTorqueResiduals<LastNodeConstraints, kLinks>;
      return nlp->AddStateBlock<kNodeInputs, kState, F::kNumOutputs, kCurved>(
          block, F{r.node});
    }
    case BlockKind::kTipPlacement:
    case BlockKind::kTipVelocity:
      break;  // added above
  }
  return -1;
}

}  // namespace walking
}  // namespace walkopt

#endif  // WALKOPT_WALKING_STEP_BLOCKS_IMPL_H_
