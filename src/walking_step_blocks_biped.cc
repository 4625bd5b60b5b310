// AddNodeBlock for the 4-link biped's exact node size.
#include "walking_step_blocks_impl.h"

namespace walkopt {
namespace walking {

template int AddNodeBlock<kBipedNodeInputs>(const BlockRequest&, AutoDiffNlp*);

}  // namespace walking
}  // namespace walkopt
