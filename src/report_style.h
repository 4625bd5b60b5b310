// The report's colours, shared by every figure so that a leg has one colour
// throughout: the right (stance) leg, links 0 and 1 and the stance-foot
// reactions tau_F, in blue; the left (swing) leg, links 2 and 3 and the
// swing-foot reactions lambda, in orange. Both are distinguishable with the
// common colour-vision deficiencies (a blue/orange pair).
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
// names); anything else (a trunk) is neutral.
inline const char* LinkColour(const std::string& name, bool light = false) {
  if (name.rfind("right", 0) == 0)
    return light ? kRightLightColour : kRightColour;
  if (name.rfind("left", 0) == 0) return light ? kLeftLightColour : kLeftColour;
  return kNeutralColour;
}

}  // namespace walkopt

#endif  // WALKOPT_REPORT_STYLE_H_
