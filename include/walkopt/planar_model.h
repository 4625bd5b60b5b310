// walkopt: a planar kinematic tree of rigid links, described by data.
//
// The root is the stance ankle P0, carried by three fictitious joints of zero
// length and mass: x translation, y translation, rotation (q[0], q[1], q[2]).
// Each link then adds one revolute joint at its proximal end, which sits at
// the distal end of its parent link (or at P0 for parent -1; or at the
// parent's own proximal joint when `attach_to_parent_proximal`, which is how
// a trunk and a swing thigh both start at the hip). Joint angles
// are relative: the absolute angle of link i, measured counter-clockwise from
// the +x axis, is phi_i = phi_parent + q[3 + i], with phi_root = q[2]. So a
// model with n links has q in R^(3+n). See docs/model.md for the figure.
//
// The seed's 4-link biped (SeedBiped) is the chain
//   P0 right ankle -> right shank -> P1 knee -> right thigh -> P2 hip ->
//   left thigh -> P3 knee -> left shank -> P4 left ankle (the tip),
// so q = (x0, y0, rot0, q1 ankle, q2 knee, q3 hip, q4 knee) in R^7.
//
// Joints are numbered like points: P0 is the root, P(i+1) the distal end of
// link i. So the seed's P0..P4 are exactly its ankle, knee, hip, knee, ankle.
//
// A model is immutable once built; algorithms take it by const reference
// and keep their scratch values elsewhere (kinematics.h). Pitfalls:
//  - rot0 and the first link's angle are redundant whenever nothing lies
//    between them (the seed's case): M(q) is then only positive
//    semi-definite, with null vector e_rot0 - e_q1. Hold rot0 at 0.
//  - Joint limits bound the relative angle q[3 + i], not phi_i; the presets'
//    limits assume rot0 = 0 and are documented in docs/model.md.
#ifndef WALKOPT_PLANAR_MODEL_H_
#define WALKOPT_PLANAR_MODEL_H_

#include <limits>
#include <string>
#include <vector>

namespace walkopt {

struct Link {
  // Unique within a model, PlanarModel::IsValidLinkName: it names the
  // link's columns in results and its keys in configs.
  std::string name;
  int parent = -1;             // index of the parent link; -1: the root P0
  double length = 0.0;         // m, proximal joint to distal joint
  double mass = 0.0;           // kg, one point mass on the link axis
  double mass_position = 0.0;  // m, from the proximal joint along the link
  double inertia = 0.0;        // kg m^2, about the point mass (0: none)
  // The proximal joint sits at the parent's proximal joint rather than at
  // its distal end. Only for a link with a parent link: a root link's
  // joint is P0 either way, and IsValid refuses the flag there.
  bool attach_to_parent_proximal = false;
  // Limits of the relative joint angle q[3 + i], rad.
  double joint_min = -std::numeric_limits<double>::infinity();
  double joint_max = std::numeric_limits<double>::infinity();
  // Left/right symmetry of a gait: at t = T this link plays the role that
  // link `mirror` played at t = 0. With `mirror_reversed` the mirror is
  // traversed the other way, so phi_i(0) = phi_mirror(T) +- pi (+ for the
  // link of the pair nearer P0; docs/formulation.md, Symmetry); it needs
  // a mirror (IsValid).
  int mirror = -1;  // -1: the link maps to itself
  bool mirror_reversed = false;
};

class PlanarModel {
 public:
  static constexpr int kNumRootCoordinates = 3;
  static constexpr int kMaxLinks = 8;

  PlanarModel() = default;
  PlanarModel(std::string name, std::vector<Link> links, int tip_link,
              double gravity = 9.81);

  // The seed's 4-link biped with RABBIT's leg parameters and anatomical
  // joint limits (both cited in docs/model.md).
  static PlanarModel SeedBiped();
  // SeedBiped plus RABBIT's trunk at the hip; the swing thigh hangs from
  // the trunk, so every joint coordinate is one of RABBIT's actuated joints
  // and its generalized force is that motor's torque.
  static PlanarModel FiveLinkBiped();
  // Two 1 m links with 1 kg at each distal end, hanging from P0; no limits.
  static PlanarModel DoublePendulum();

  // False, with a message naming the offending link and field, for a model
  // that algorithms cannot use (no links, > kMaxLinks, a parent that does not
  // precede its child, negative length or mass, mass off the link,
  // attach_to_parent_proximal on a root link, a name used twice or not
  // IsValidLinkName, ...).
  bool IsValid(std::string* error) const;
  // 1 to 64 letters, digits, '_' and '-', other than "root" and "none"
  // (which configs use for "no link").
  static bool IsValidLinkName(const std::string& name);
  // False, with the first difference, when a link and its mirror differ in
  // mass, inertia or the place of their mass (mass_position_i = length -
  // mass_position_mirror for a reversed pair, equal otherwise): the legs then
  // differ, and a step's symmetry rows describe no periodic gait of the
  // model. Links without a mirror are not compared. Requires a valid model.
  bool IsSymmetric(std::string* why) const;
  // IsValid(nullptr), evaluated once at construction (a model is immutable):
  // the cheap check that the templated algorithms make on every call.
  bool is_valid() const { return valid_; }

  const std::string& name() const { return name_; }
  const std::vector<Link>& links() const { return links_; }
  int num_links() const { return static_cast<int>(links_.size()); }
  int num_coordinates() const { return kNumRootCoordinates + num_links(); }
  // The link whose distal end carries the external force lambda (the swing
  // ankle P4 of a biped).
  int tip_link() const { return tip_link_; }
  double gravity() const { return gravity_; }  // m/s^2, acting along -y
  double total_mass() const;

  // Index of the point (0: P0, j + 1: distal end of link j) where link i's
  // proximal joint sits. Requires a valid model.
  int proximal_point(int i) const;
  // True when link `link` is `ancestor` or lies in its subtree, i.e. when the
  // joint of `ancestor` moves `link`. Requires a valid model.
  bool InSubtree(int link, int ancestor) const;

 private:
  std::string name_;
  std::vector<Link> links_;
  int tip_link_ = -1;
  double gravity_ = 9.81;
  bool valid_ = false;
};

}  // namespace walkopt

#endif  // WALKOPT_PLANAR_MODEL_H_
