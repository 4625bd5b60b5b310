// Adds the walking step's node blocks to an AutoDiffNlp. The Jet
// instantiations of the node functors are heavy to compile, so each input
// size lives in a translation unit of its own (walking_step_blocks_*.cc) and
// the transcription itself (walking_step_problem.cc) is plain code that
// describes blocks with BlockRequest.
#ifndef WALKOPT_WALKING_STEP_BLOCKS_H_
#define WALKOPT_WALKING_STEP_BLOCKS_H_

#include <string>
#include <vector>

#include "walking_step_functors.h"
#include "walkopt/autodiff_nlp.h"

namespace walkopt {
namespace walking {

enum class BlockKind {
  kFirstNode,     // FirstNodeConstraints
  kInteriorNode,  // InteriorNodeConstraints
  kLastNode,      // LastNodeConstraints
  kTipPlacement,  // TipPlacement
  kTorqueCost,    // NodeTorqueCost (an objective term)
};

struct BlockRequest {
  BlockKind kind = BlockKind::kInteriorNode;
  NodeContext node;
  double sign = 1.0;  // kTipPlacement only
  std::string family;
  std::vector<int> inputs;  // node layout, padded to the block size
  std::vector<double> lower, upper;
};

// Rows a block of this kind adds (0 for the cost term).
int NumOutputs(BlockKind kind);

// The node-layout block sizes compiled in: the 4-link biped exactly
// (4 * 4 + 4 inputs), every other model padded to kMaxLinks links.
constexpr int kBipedNodeInputs = 4 * 4 + 4;
constexpr int kPaddedNodeInputs = 4 * PlanarModel::kMaxLinks + 4;
int NodeBlockSize(int num_links);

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
