// The definition of AddNodeBlock, included by the one translation unit per
// block size that instantiates it.
#ifndef WALKOPT_WALKING_STEP_BLOCKS_IMPL_H_
#define WALKOPT_WALKING_STEP_BLOCKS_IMPL_H_

#include "walking_step_blocks.h"

namespace walkopt {
namespace walking {

template <int kNodeInputs>
int AddNodeBlock(const BlockRequest& r, AutoDiffNlp* nlp) {
  switch (r.kind) {
    case BlockKind::kFirstNode:
      return nlp
          ->AddConstraintBlock<kNodeInputs, FirstNodeConstraints::kNumOutputs>(
              r.family, FirstNodeConstraints{r.node}, r.inputs, r.lower,
              r.upper);
    case BlockKind::kInteriorNode:
      return nlp->AddConstraintBlock<kNodeInputs,
                                     InteriorNodeConstraints::kNumOutputs>(
          r.family, InteriorNodeConstraints{r.node}, r.inputs, r.lower,
          r.upper);
    case BlockKind::kLastNode:
      return nlp
          ->AddConstraintBlock<kNodeInputs, LastNodeConstraints::kNumOutputs>(
              r.family, LastNodeConstraints{r.node}, r.inputs, r.lower,
              r.upper);
    case BlockKind::kTipPlacement:
      return nlp->AddConstraintBlock<kNodeInputs, TipPlacement::kNumOutputs>(
          r.family, TipPlacement{r.node, r.sign}, r.inputs, r.lower, r.upper);
    case BlockKind::kTorqueCost:
      nlp->AddObjectiveTerm<kNodeInputs>(NodeTorqueCost{r.node}, r.inputs);
      return -1;
  }
  return -1;
}

}  // namespace walking
}  // namespace walkopt

#endif  // WALKOPT_WALKING_STEP_BLOCKS_IMPL_H_
