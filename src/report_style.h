// The report's colours, shared by every figure so that a leg has one colour
// throughout: the right (stance) leg's links and the stance-foot reactions
// tau_F in blue; the left (swing) leg's links and the swing-foot reactions
// lambda in orange; other links (a trunk) in grey. Blue and orange stay
// distinguishable with the common colour-vision deficiencies.
#ifndef WALKOPT_REPORT_STYLE_H_
#define WALKOPT_REPORT_STYLE_H_

#include <string>

namespace walkopt {

inline constexpr const char* kRightColour = "#1f5fbf";
inline constexpr const char* kLeftColour = "#e0560b";
inline constexpr const char* kNeutralColour = "#555555";
inline constexpr const char* kSingleSupportColour = "#f2f2f2";
inline constexpr const char* kDoubleSupportColour = "#fbe3cf";
inline constexpr const char* kContactColour = "#8a2be2";

// The colour of a side (LinkSides in report_figures.h): the stance leg's,
// "right" or "stance", in blue; the swing leg's, "left" or "swing", in
// orange; none ("") neutral.
inline const char* SideColour(const std::string& side) {
  if (side == "right" || side == "stance") return kRightColour;
  if (side == "left" || side == "swing") return kLeftColour;
  return kNeutralColour;
}

}  // namespace walkopt

#endif  // WALKOPT_REPORT_STYLE_H_
