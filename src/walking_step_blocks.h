// Adds the walking step's node blocks to an AutoDiffNlp. The Jet
// instantiations of the node functors are heavy to compile, so each input
// size lives in a translation unit of its own (walking_step_blocks_*.cc) and
// the transcription itself (walking_step_problem.cc) is plain code that
// describes blocks with BlockRequest.
//
// Every node block is an AddStateBlock (autodiff_nlp.h) over the node state
// (walking_step_functors.h): its functor is differentiated over 3 n + 4
// values instead of the 4 n + 4 inputs, and the node's torque cost is the
// last output of its constraint block, so that the dynamics are
// differentiated once per node (docs/performance.md has the measurements).
#ifndef WALKOPT_WALKING_STEP_BLOCKS_H_
#define WALKOPT_WALKING_STEP_BLOCKS_H_

#include <string>
#include <vector>

#include "walking_step_functors.h"
#include "walkopt/autodiff_nlp.h"

namespace walkopt {
namespace walking {

enum class BlockKind {
  kFirstNode,     // FirstNodeConstraints and the node's torque cost
  kInteriorNode,  // InteriorNodeConstraints and the node's torque cost
  kLastNode,      // LastNodeConstraints and the node's torque cost
  kTipPlacement,  // TipPlacement
  kTipVelocity,   // TipVelocity
};

struct BlockRequest {
  BlockKind kind = BlockKind::kInteriorNode;
  // node.cost_weight weights the node's share of f0 (node kinds).
  NodeContext node;
  double sign = 1.0;  // kTipPlacement only
  std::string family;
  std::vector<int> inputs;  // node layout, padded to the block size
  std::vector<double> lower, upper;
};

// Constraint rows a block of this kind adds.
int NumOutputs(BlockKind kind);

// The node-layout block sizes compiled in: the 4-link biped exactly
// (4 * 4 + 4 inputs, 3 * 4 + 4 states), every other model padded to
// kMaxLinks links.
constexpr int kBipedNodeInputs = 4 * 4 + 4;
constexpr int kPaddedNodeInputs = 4 * PlanarModel::kMaxLinks + 4;
constexpr int NodeStateSize(int node_inputs) {
  return 3 * ((node_inputs - 4) / 4) + 4;
}
int NodeBlockSize(int num_links);

// A of z = A u for this node (kNumState x kNumInputs, row-major; the
// layouts are in walking_step_functors.h): the spline basis weights for
// q, qd, qdd, ones for lambda (where it is a variable) and sl.
std::vector<double> NodeStateMap(const NodeContext& node, int num_inputs,
                                 int num_state);
// The node state's q, qd and sl (StateBlockOptions::curved_states): every
// node functor is affine in qdd, lambda and the slack jointly.
std::vector<int> NodeCurvedStates(const NodeContext& node);

// Adds the block to `nlp`; returns the first row (or -1 for a cost term).
template <int kNodeInputs>
int AddNodeBlock(const BlockRequest& request, AutoDiffNlp* nlp);

extern template int AddNodeBlock<kBipedNodeInputs>(const BlockRequest&,
                                                   AutoDiffNlp*);
extern template int AddNodeBlock<kPaddedNodeInputs>(const BlockRequest&,
                                                    AutoDiffNlp*);

}  // namespace walking
}  // namespace walkopt

#endif  // WALKOPT_WALKING_STEP_BLOCKS_H_
