#include "walkopt/planar_model.h"

#include <cmath>
#include <sstream>
#include <utility>

namespace walkopt {
namespace {

// RABBIT's legs (Chevallereau et al., "RABBIT: a testbed for advanced
// control theory", IEEE Control Systems Magazine 23(5), 2003): tibia 0.4 m,
// 3.2 kg, centre of mass 0.128 m below the knee; femur 0.4 m, 6.8 kg, centre
// of mass 0.163 m below the hip. The seed models point masses only.
constexpr double kShankLength = 0.4;
constexpr double kShankMass = 3.2;
constexpr double kShankMassBelowKnee = 0.128;
constexpr double kThighLength = 0.4;
constexpr double kThighMass = 6.8;
constexpr double kThighMassBelowHip = 0.163;
// RABBIT's torso: 0.625 m, 12 kg, centre of mass 0.2 m above the hip.
constexpr double kTrunkLength = 0.625;
constexpr double kTrunkMass = 12.0;
constexpr double kTrunkMassAboveHip = 0.2;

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

// The four leg links of the seed's chain, stance ankle to swing ankle.
std::vector<Link> LegChain() {
  return {
      MakeLink("right_shank", -1, kShankLength, kShankMass,
               kShankLength - kShankMassBelowKnee, 3, true),
      MakeLink("right_thigh", 0, kThighLength, kThighMass,
               kThighLength - kThighMassBelowHip, 2, true),
      MakeLink("left_thigh", 1, kThighLength, kThighMass, kThighMassBelowHip,
               1, true),
      MakeLink("left_shank", 2, kShankLength, kShankMass, kShankMassBelowKnee,
               0, true),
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
      gravity_(gravity) {}

PlanarModel PlanarModel::SeedBiped() {
  return PlanarModel("seed_biped", LegChain(), 3);
}

PlanarModel PlanarModel::FiveLinkBiped() {
  std::vector<Link> links = LegChain();
  // The trunk hangs off the hip (the distal end of the right thigh) and is
  // inserted before the swing leg so that parents precede children.
  Link trunk = MakeLink("trunk", 1, kTrunkLength, kTrunkMass,
                        kTrunkMassAboveHip, -1, false);
  links.insert(links.begin() + 2, trunk);
  links[0].mirror = 4;  // right shank <-> left shank
  links[1].mirror = 3;  // right thigh <-> left thigh
  links[3].parent = 1;  // left thigh also starts at the hip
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

double PlanarModel::total_mass() const {
  double mass = 0.0;
  for (const Link& link : links_) mass += link.mass;
  return mass;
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
    const std::string where = "link " + std::to_string(i) + " ('" +
                              link.name + "'): ";
    if (link.parent < -1 || link.parent >= i) {
      return Fail(error, where + "parent must be -1 or an earlier link");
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
    if (std::isnan(link.joint_min) || std::isnan(link.joint_max) ||
        link.joint_min > link.joint_max) {
      return Fail(error, where + "joint_min must not exceed joint_max");
    }
    if (link.mirror < -1 || link.mirror >= num_links()) {
      return Fail(error, where + "mirror must be -1 or a link index");
    }
    if (link.mirror >= 0 && links_[link.mirror].mirror != i) {
      return Fail(error, where + "mirror must be mutual");
    }
  }
  if (total_mass() <= 0.0) return Fail(error, "total mass must be > 0");
  return true;
}

}  // namespace walkopt
