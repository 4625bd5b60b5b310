#include "walkopt/planar_model.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <utility>

namespace walkopt {
namespace {

// RABBIT's legs as tabulated by Westervelt, Grizzle and Koditschek, "Hybrid
// zero dynamics of planar biped walkers", IEEE TAC 48(1), 2003 (the robot is
// described in Chevallereau et al., "RABBIT: a testbed for advanced control
// theory", IEEE Control Systems Magazine 23(5), 2003): tibia 0.4 m, 3.2 kg,
// centre of mass 0.128 m below the knee; femur 0.4 m, 6.8 kg, centre of mass
// 0.163 m below the hip. The seed models point masses only, so the tabulated
// link inertias are not used. docs/model.md records how this was checked.
constexpr double kShankLength = 0.4;
constexpr double kShankMass = 3.2;
constexpr double kShankMassBelowKnee = 0.128;
constexpr double kThighLength = 0.4;
constexpr double kThighMass = 6.8;
constexpr double kThighMassBelowHip = 0.163;
// RABBIT's torso (Chevallereau et al. 2003): 0.625 m, 12 kg (the robot's
// 32 kg total), centre of mass 0.2 m above the hip.
constexpr double kTrunkLength = 0.625;
constexpr double kTrunkMass = 12.0;
constexpr double kTrunkMassAboveHip = 0.2;

// Joint limits from the adult ranges of motion of the American Academy of
// Orthopaedic Surgeons ("Joint Motion: Method of Measuring and Recording",
// 1965): knee flexion 0..135 deg with no hyperextension, hip flexion 120 deg
// and extension 30 deg. RABBIT's own mechanical stops are not tabulated in
// the sources above. The signs follow from the chain's direction (see
// docs/model.md): a flexed stance knee has q > 0, a flexed swing knee q < 0.
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;
constexpr double kKneeFlexion = 135.0 * kDegree;
constexpr double kHipFlexion = 120.0 * kDegree;
constexpr double kHipExtension = 30.0 * kDegree;

Link MakeLink(std::string name, int parent, double length, double mass,
              double mass_position, int mirror, bool mirror_reversed) {
  Link link;
  link.name = std::move(name);
  link.parent = parent;
  link.length = length;
  link.mass = mass;
  link.mass_position = mass_position;
  link.mirror = mirror;
  link.mirror_reversed = mirror_reversed;
  return link;
}

Link WithLimits(Link link, double joint_min, double joint_max) {
  link.joint_min = joint_min;
  link.joint_max = joint_max;
  return link;
}

// The four leg links of the seed's chain, stance ankle to swing ankle.
// Limits: the stance shank stays above the ground line through P0 (with
// rot0 = 0); the knees do not hyperextend; the angle between the thighs is
// at most one hip's flexion plus the other's extension, either way round.
std::vector<Link> LegChain() {
  const double kHipSpread = kHipFlexion + kHipExtension;
  return {
      WithLimits(MakeLink("right_shank", -1, kShankLength, kShankMass,
                          kShankLength - kShankMassBelowKnee, 3, true),
                 0.0, kPi),
      WithLimits(MakeLink("right_thigh", 0, kThighLength, kThighMass,
                          kThighLength - kThighMassBelowHip, 2, true),
                 0.0, kKneeFlexion),
      WithLimits(MakeLink("left_thigh", 1, kThighLength, kThighMass,
                          kThighMassBelowHip, 1, true),
                 -kPi - kHipSpread, -kPi + kHipSpread),
      WithLimits(MakeLink("left_shank", 2, kShankLength, kShankMass,
                          kShankMassBelowKnee, 0, true),
                 -kKneeFlexion, 0.0),
  };
}

bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

}  // namespace

PlanarModel::PlanarModel(std::string name, std::vector<Link> links,
                         int tip_link, double gravity)
    : name_(std::move(name)),
      links_(std::move(links)),
      tip_link_(tip_link),
      gravity_(gravity) {
  valid_ = IsValid(nullptr);
}

PlanarModel PlanarModel::SeedBiped() {
  return PlanarModel("seed_biped", LegChain(), 3);
}

PlanarModel PlanarModel::FiveLinkBiped() {
  std::vector<Link> links = LegChain();
  // The trunk stands on the hip (the distal end of the right thigh); its
  // angle relative to the stance thigh is minus that hip's flexion. The
  // swing thigh hangs from the trunk's proximal joint, the hip, so its
  // relative angle is pi less than the swing hip's flexion. Links are
  // ordered so that parents precede children.
  Link trunk = WithLimits(MakeLink("trunk", 1, kTrunkLength, kTrunkMass,
                                   kTrunkMassAboveHip, -1, false),
                          -kHipFlexion, kHipExtension);
  links.insert(links.begin() + 2, trunk);
  links[0].mirror = 4;  // right shank <-> left shank
  links[1].mirror = 3;  // right thigh <-> left thigh
  links[3].parent = 2;  // left thigh, from the hip
  links[3].attach_to_parent_proximal = true;
  links[3].joint_min = -kPi - kHipExtension;
  links[3].joint_max = -kPi + kHipFlexion;
  links[3].mirror = 1;
  links[4].parent = 3;
  links[4].mirror = 0;
  return PlanarModel("five_link_biped", links, 4);
}

PlanarModel PlanarModel::DoublePendulum() {
  return PlanarModel("double_pendulum",
                     {MakeLink("upper", -1, 1.0, 1.0, 1.0, -1, false),
                      MakeLink("lower", 0, 1.0, 1.0, 1.0, -1, false)},
                     1);
}

int PlanarModel::proximal_point(int i) const {
  const Link& link = links_[i];
  if (link.parent < 0) return 0;
  if (link.attach_to_parent_proximal) return proximal_point(link.parent);
  return link.parent + 1;
}

bool PlanarModel::InSubtree(int link, int ancestor) const {
  for (int i = link; i >= 0; i = links_[i].parent) {
    if (i == ancestor) return true;
  }
  return false;
}

double PlanarModel::total_mass() const {
  double mass = 0.0;
  for (const Link& link : links_) mass += link.mass;
  return mass;
}

bool PlanarModel::IsSymmetric(std::string* why) const {
  auto differ = [](double a, double b) {
    return std::abs(a - b) > 1e-9 * std::max({1.0, std::abs(a), std::abs(b)});
  };
  for (int i = 0; i < num_links(); ++i) {
    const Link& link = links_[i];
    if (link.mirror <= i) continue;  // each pair once; self-mirrors are fine
    const Link& mirror = links_[link.mirror];
    // Where the mirror's mass sits, measured as `link` measures it.
    const double position = link.mirror_reversed
                                ? mirror.length - mirror.mass_position
                                : mirror.mass_position;
    // No values: a sweep's cases then share one message.
    std::string difference;
    if (differ(link.mass, mirror.mass)) {
      difference = "mass";
    } else if (differ(link.inertia, mirror.inertia)) {
      difference = "inertia";
    } else if (differ(link.mass_position, position)) {
      difference = link.mirror_reversed
                       ? "mass_position (a pair traversed reversed needs "
                         "mass_position = length - the mirror's)"
                       : "mass_position";
    } else {
      continue;
    }
    if (why != nullptr) {
      *why = "links '" + link.name + "' and '" + mirror.name +
             "' are mirrors but differ in " + difference;
    }
    return false;
  }
  return true;
}

bool PlanarModel::IsValidLinkName(const std::string& name) {
  if (name.empty() || name.size() > 64 || name == "root" || name == "none") {
    return false;
  }
  for (char c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-')
      return false;
  }
  return true;
}

bool PlanarModel::IsValid(std::string* error) const {
  if (links_.empty()) return Fail(error, "model has no links");
  if (num_links() > kMaxLinks) {
    std::ostringstream out;
    out << "model has " << num_links() << " links; at most " << kMaxLinks
        << " are supported";
    return Fail(error, out.str());
  }
  if (!std::isfinite(gravity_) || gravity_ < 0.0) {
    return Fail(error, "gravity must be finite and >= 0");
  }
  if (tip_link_ < 0 || tip_link_ >= num_links()) {
    return Fail(error, "tip_link must index a link (0.." +
                           std::to_string(num_links() - 1) + ")");
  }
  for (int i = 0; i < num_links(); ++i) {
    const Link& link = links_[i];
    const std::string where =
        "link " + std::to_string(i) + " ('" + link.name + "'): ";
    if (!IsValidLinkName(link.name)) {
      return Fail(error, where +
                             "name must be 1 to 64 letters, digits, '_' and "
                             "'-', other than 'root' and 'none'");
    }
    for (int j = 0; j < i; ++j) {
      if (links_[j].name == link.name) {
        return Fail(error,
                    where + "name already used by link " + std::to_string(j));
      }
    }
    if (link.parent < -1 || link.parent >= i) {
      return Fail(error, where + "parent must be -1 or an earlier link");
    }
    if (link.parent < 0 && link.attach_to_parent_proximal) {
      // Its joint is P0 either way: the flag would do nothing.
      return Fail(error, where +
                             "attach_to_parent_proximal needs a parent link "
                             "(a root link's joint is P0)");
    }
    if (!std::isfinite(link.length) || link.length < 0.0) {
      return Fail(error, where + "length must be finite and >= 0");
    }
    if (!std::isfinite(link.mass) || link.mass < 0.0) {
      return Fail(error, where + "mass must be finite and >= 0");
    }
    if (!std::isfinite(link.mass_position) || link.mass_position < 0.0 ||
        link.mass_position > link.length) {
      return Fail(error, where + "mass_position must lie in [0, length]");
    }
    if (!std::isfinite(link.inertia) || link.inertia < 0.0) {
      return Fail(error, where + "inertia must be finite and >= 0");
    }
    if (std::isnan(link.joint_min) || std::isnan(link.joint_max)) {
      return Fail(error, where + "joint_min and joint_max must not be NaN");
    }
    if (link.joint_min > link.joint_max) {
      return Fail(error, where + "joint_min must not exceed joint_max");
    }
    if (link.mirror < -1 || link.mirror >= num_links()) {
      return Fail(error, where + "mirror must be -1 or a link index");
    }
    if (link.mirror >= 0 && links_[link.mirror].mirror != i) {
      return Fail(error, where + "mirror must be mutual");
    }
    if (link.mirror_reversed && (link.mirror < 0 || link.mirror == i)) {
      return Fail(error, where +
                             "mirror_reversed needs a mirror link other "
                             "than itself");
    }
    if (link.mirror >= 0 && link.length != links_[link.mirror].length) {
      // The step's symmetry rows then contradict its foot placement.
      return Fail(error, where + "length differs from its mirror's");
    }
  }
  const double mass = total_mass();
  if (!(mass > 0.0) || !std::isfinite(mass)) {
    return Fail(error, "total mass must be finite and > 0");
  }
  return true;
}

}  // namespace walkopt
