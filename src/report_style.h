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
inline constexpr const char* kRightLightColour = "#7aa6e8";
inline constexpr const char* kLeftColour = "#e0560b";
inline constexpr const char* kLeftLightColour = "#f3a36f";
inline constexpr const char* kNeutralColour = "#555555";
inline constexpr const char* kSingleSupportColour = "#f2f2f2";
inline constexpr const char* kDoubleSupportColour = "#fbe3cf";
inline constexpr const char* kContactColour = "#8a2be2";

// The side of a link, from its name: "right_*" and "left_*" (the presets'
// names); anything else (a trunk) has none ("") and is neutral.
inline std::string LinkSide(const std::string& name) {
  if (name.rfind("right", 0) == 0) return "right";
  if (name.rfind("left", 0) == 0) return "left";
  return "";
}

inline const char* LinkColour(const std::string& name, bool light = false) {
  const std::string side = LinkSide(name);
  if (side == "right") return light ? kRightLightColour : kRightColour;
  if (side == "left") return light ? kLeftLightColour : kLeftColour;
  return kNeutralColour;
}

}  // namespace walkopt

#endif  // WALKOPT_REPORT_STYLE_H_
