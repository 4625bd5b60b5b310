// The config loader: every kind of bad input gives one exact message; good
// configs resolve to the expected cases; ids, order and shards are
// deterministic.
#include "config_loader.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "option_keys.h"
#include "walkopt/config_error.h"
#include "walkopt/study.h"
#include "walkopt/walking_step.h"

namespace walkopt {
namespace {

std::string SourceDir() {
  const char* dir = std::getenv("WALKOPT_SOURCE_DIR");
  return dir != nullptr ? dir : "..";
}

std::string LoadError(const std::string& yaml,
                      const std::vector<std::string>& overrides = {}) {
  try {
    LoadStudyFromString(yaml, "test.yaml", overrides);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "(no error)";
}

struct BadConfig {
  const char* name;
  const char* yaml;
  const char* message;
};

const BadConfig kBadConfigs[] = {
    {"negative period", "task:\n  period: -0.4\n",
     "test.yaml:2:11: task.period: value out of range: found -0.4; allowed: "
     "a number >= 0.001 (s)"},
    {"zero period", "task: {period: 0}\n",
     "test.yaml:1:16: task.period: value out of range: found 0; allowed: a "
     "number >= 0.001 (s)"},
    {"unknown key with did-you-mean", "task:\n  perod: 0.4\n",
     "test.yaml:2:3: task.perod: unknown key: found 'perod'; allowed: period, "
     "sl_guess, min_speed, num_nodes, num_control_points, clearance_height, "
     "joint_limits, soft_landing (did you mean 'period'?)"},
    {"key in the wrong section", "task:\n  mu_static: 0.4\n",
     "test.yaml:2:3: task.mu_static: unknown key: found 'mu_static'; allowed: "
     "period, sl_guess, min_speed, num_nodes, num_control_points, "
     "clearance_height, joint_limits, soft_landing (did you mean "
     "'contact.mu_static'?)"},
    {"unknown section", "contacts:\n  mu_static: 0.4\n",
     "test.yaml:1:1: contacts: unknown key: found 'contacts'; allowed: name, "
     "description, warm_start, model, task, contact, continuation, solver, "
     "output, sweep, cases (did you mean 'contact'?)"},
    {"duplicate key", "task:\n  period: 0.4\n  period: 0.5\n",
     "test.yaml:3:3: task.period: duplicate key: found 'period' again (first "
     "at line 2, column 3); allowed: each key once per map"},
    {"duplicate section", "task: {period: 0.4}\nsolver: {}\ntask: {}\n",
     "test.yaml:3:1: task: duplicate key: found 'task' again (first at line "
     "1, column 1); allowed: each key once per map"},
    {"quoted number", "task:\n  period: \"0.4\"\n",
     "test.yaml:2:11: task.period: wrong type: found a string \"0.4\"; "
     "allowed: a number >= 0.001 (s)"},
    {"word for a number", "task:\n  period: fast\n",
     "test.yaml:2:11: task.period: wrong type: found 'fast'; allowed: a "
     "number >= 0.001 (s)"},
    {"list for a number", "task:\n  period: [0.4]\n",
     "test.yaml:2:11: task.period: wrong type: found a list; allowed: a "
     "number >= 0.001 (s)"},
    {"null value", "task:\n  period:\n",
     "test.yaml:2:3: task.period: wrong type: found nothing (null); allowed: "
     "a number >= 0.001 (s)"},
    {"section not a map", "task: 3\n",
     "test.yaml:1:7: task: wrong type: found '3'; allowed: a map of period, "
     "sl_guess, min_speed, num_nodes, num_control_points, clearance_height, "
     "joint_limits, soft_landing"},
    {"one node", "task:\n  num_nodes: 1\n",
     "test.yaml:2:14: task.num_nodes: value out of range: found 1; allowed: "
     "an integer in [4, 100000]"},
    {"three control points", "task:\n  num_control_points: 3\n",
     "test.yaml:2:23: task.num_control_points: value out of range: found 3; "
     "allowed: an integer in [4, 10000]"},
    {"negative stall repairs", "solver:\n  qp_shortcut_stall_repairs: -1\n",
     "test.yaml:2:30: solver.qp_shortcut_stall_repairs: value out of range: "
     "found -1; allowed: an integer in [0, 1000]"},
    {"negative block solves", "solver:\n  qp_shortcut_block_solves: -1\n",
     "test.yaml:2:29: solver.qp_shortcut_block_solves: value out of range: "
     "found -1; allowed: an integer in [0, 100]"},
    {"negative block size", "solver:\n  qp_shortcut_block_min_variables: -1\n",
     "test.yaml:2:36: solver.qp_shortcut_block_min_variables: value out of "
     "range: found -1; allowed: an integer in [0, 100000000]"},
    {"negative decreases", "solver:\n  hessian_regularization_decreases: -1\n",
     "test.yaml:2:37: solver.hessian_regularization_decreases: value out of "
     "range: found -1; allowed: an integer in [0, 100]"},
    {"one coarse node", "continuation:\n  coarse_num_nodes: 1\n",
     "test.yaml:2:21: continuation.coarse_num_nodes: value out of range: "
     "found 1; allowed: 0 (off) or an integer in [4, 100000]"},
    {"one grid level", "continuation:\n  grid_levels: 1\n",
     "test.yaml:2:16: continuation.grid_levels: value out of range: found 1; "
     "allowed: an integer in [2, 20]"},
    {"fractional integer", "task:\n  num_nodes: 19.5\n",
     "test.yaml:2:14: task.num_nodes: wrong type: found 19.5; allowed: an "
     "integer in [4, 100000]"},
    {"huge integer", "task:\n  num_nodes: 99999999999\n",
     "test.yaml:2:14: task.num_nodes: value out of range: found 99999999999; "
     "allowed: an integer in [4, 100000]"},
    {"NaN", "contact:\n  mu_static: .nan\n",
     "test.yaml:2:14: contact.mu_static: not a finite number: found '.nan'; "
     "allowed: a number >= 0"},
    {"Inf", "task:\n  period: .inf\n",
     "test.yaml:2:11: task.period: not a finite number: found '.inf'; "
     "allowed: a number >= 0.001 (s)"},
    {"time limit of minus infinity", "solver:\n  max_seconds: -.inf\n",
     "test.yaml:2:16: solver.max_seconds: value out of range: found -.inf; "
     "allowed: a number > 0 (s) or .inf (no limit)"},
    {"NaN time limit", "solver:\n  max_seconds: .nan\n",
     "test.yaml:2:16: solver.max_seconds: not a number: found '.nan'; "
     "allowed: a number > 0 (s) or .inf (no limit)"},
    {"overflow", "task:\n  period: 1e999\n",
     "test.yaml:2:11: task.period: not a finite number: found '1e999'; "
     "allowed: a number >= 0.001 (s)"},
    {"negative friction", "contact:\n  mu_static: -0.1\n",
     "test.yaml:2:14: contact.mu_static: value out of range: found -0.1; "
     "allowed: a number >= 0"},
    {"dynamic above static friction",
     "contact:\n  mu_static: 0.5\n  mu_dynamic: 0.7\n",
     "test.yaml:3:15: contact.mu_dynamic: value out of range: found 0.7 > "
     "contact.mu_static = 0.5; allowed: 0 <= mu_dynamic <= mu_static"},
    {"more control points than nodes",
     "task:\n  num_nodes: 12\n  num_control_points: 14\n",
     "test.yaml:3:23: task.num_control_points: value out of range: found 14 "
     "> task.num_nodes = 12; allowed: an integer in [4, task.num_nodes]"},
    {"fewer nodes than the default control points", "task:\n  num_nodes: 6\n",
     "test.yaml:2:14: task.num_nodes: value out of range: found 6 < "
     "task.num_control_points = 9; allowed: an integer >= "
     "task.num_control_points"},
    {"a coarse grid with fewer nodes than control points",
     "continuation:\n  coarse_num_nodes: 7\n",
     "test.yaml:2:21: continuation.coarse_num_nodes: value out of range: "
     "found 7 < continuation.coarse_num_control_points = 9; allowed: 0 "
     "(off) or an integer >= continuation.coarse_num_control_points"},
    {"two coarse nodes", "continuation:\n  coarse_num_nodes: 2\n",
     "test.yaml:2:21: continuation.coarse_num_nodes: value out of range: "
     "found 2; allowed: 0 (off) or an integer in [4, 100000]"},
    {"largest complementarity penalty below the first",
     "contact:\n  complementarity_penalty: 1e4\n"
     "  max_complementarity_penalty: 1e3\n",
     "test.yaml:3:32: contact.max_complementarity_penalty: value out of "
     "range: found 1000 < contact.complementarity_penalty = 10000; allowed: "
     "a number >= contact.complementarity_penalty"},
    {"acceptable below tolerance",
     "solver:\n  tolerance: 1e-6\n  acceptable_tolerance: 1e-8\n",
     "test.yaml:3:25: solver.acceptable_tolerance: value out of range: found "
     "1e-08 < solver.tolerance = 1e-06; allowed: a number >= "
     "solver.tolerance"},
    {"bad enum", "solver:\n  backend: sqpp\n",
     "test.yaml:2:12: solver.backend: value not allowed: found 'sqpp'; "
     "allowed: sqp | ipopt (did you mean 'sqp'?)"},
    {"bad hessian", "solver:\n  hessian: gauss\n",
     "test.yaml:2:12: solver.hessian: value not allowed: found 'gauss'; "
     "allowed: exact | quasi_newton | gauss_newton"},
    {"gauss-newton for the walking step", "solver:\n  hessian: gauss_newton\n",
     "test.yaml:2:12: solver.hessian: not available for the walking step: "
     "found 'gauss_newton' (the walking-step objective is not declared as "
     "least-squares residuals); allowed: exact | quasi_newton"},
    {"bad bool", "task:\n  joint_limits: maybe\n",
     "test.yaml:2:17: task.joint_limits: wrong type: found 'maybe'; allowed: "
     "true or false"},
    {"YAML syntax error", "task: [1, 2\n",
     "test.yaml:2:1: YAML syntax error: end of sequence flow not found; "
     "allowed: well-formed YAML (https://yaml.org/spec/1.2/)"},
    {"bad indentation", "task:\n  period: 0.4\n    sl_guess: 0.3\n",
     "test.yaml:3:13: YAML syntax error: illegal map value; allowed: "
     "well-formed YAML (https://yaml.org/spec/1.2/)"},
    {"empty file", "",
     "test.yaml: empty file: found no YAML content; allowed: a study config "
     "(docs/config.md)"},
    {"only comments", "# nothing here\n\n",
     "test.yaml: empty file: found no YAML content; allowed: a study config "
     "(docs/config.md)"},
    {"not a map", "- 1\n- 2\n",
     "test.yaml:1:1: wrong type: found a list; allowed: a map of study keys "
     "(docs/config.md)"},
    {"two documents", "task: {}\n---\ntask: {}\n",
     "test.yaml:2:1: several YAML documents: found more than one document; "
     "allowed: one document per config file"},
    {"stray comma", "task: {}\n,\n",
     "test.yaml:2:1: YAML syntax error: end of map not found; allowed: "
     "well-formed YAML (https://yaml.org/spec/1.2/)"},
    {"stray comma after a list", "- a\n,\n",
     "test.yaml:2:1: YAML syntax error: unexpected ','; allowed: well-formed "
     "YAML (https://yaml.org/spec/1.2/)"},
    {"only a comma", ",",
     "test.yaml:1:1: YAML syntax error: unexpected ','; allowed: well-formed "
     "YAML (https://yaml.org/spec/1.2/)"},
    {"a half step the legs cannot reach", "task:\n  sl_guess: 2.5\n",
     "test.yaml:2:13: task.sl_guess: no automatic initial guess: found the "
     "guessed half step max(task.sl_guess, task.min_speed * task.period) = "
     "2.5 m is too long for the model's legs (it must be below 1.52 m); "
     "allowed: a "
     "half step the legs reach (lower task.sl_guess, task.min_speed or "
     "task.period)"},
    {"a half step the legs cannot reach, the period after it",
     "task:\n  sl_guess: 2.5\n  period: 0.5\n",
     "test.yaml:2:13: task.sl_guess: no automatic initial guess: found the "
     "guessed half step max(task.sl_guess, task.min_speed * task.period) = "
     "2.5 m is too long for the model's legs (it must be below 1.52 m); "
     "allowed: a half step the legs reach (lower task.sl_guess, "
     "task.min_speed or task.period)"},
    {"a least speed the legs cannot reach, the period after it",
     "task:\n  min_speed: 4\n  period: 0.5\n",
     "test.yaml:3:11: task.period: no automatic initial guess: found the "
     "guessed half step max(task.sl_guess, task.min_speed * task.period) = "
     "2 m is too long for the model's legs (it must be below 1.52 m); "
     "allowed: a half step the legs reach (lower task.sl_guess, "
     "task.min_speed or task.period)"},
    {"a least speed the legs cannot reach",
     "task:\n  period: 0.5\n  min_speed: 4\n",
     "test.yaml:3:14: task.min_speed: no automatic initial guess: found the "
     "guessed half step max(task.sl_guess, task.min_speed * task.period) = "
     "2 m is too long for the model's legs (it must be below 1.52 m); allowed: "
     "a half "
     "step the legs reach (lower task.sl_guess, task.min_speed or "
     "task.period)"},
    {"a model that is not a biped",
     "model:\n  tip_link: a\n  links:\n    - {name: a, parent: root, length: "
     "1, mass: 1, mass_position: 0.5}\n",
     "test.yaml:1:1: model: no automatic initial guess: found the automatic "
     "initial guess needs a biped: two 2-link legs from P0 to the tip, "
     "mirrored and reversed (model 'custom' has 0 links with "
     "mirror_reversed: true between P0 and its tip link; the four leg links "
     "need it, docs/model.md); allowed: a biped model (docs/model.md)"},
    {"a leg link without mirror_reversed",
     "model:\n  preset: seed_biped\n  links:\n"
     "    - {name: left_thigh, mirror_reversed: false}\n",
     "test.yaml:4:43: model.links.left_thigh.mirror_reversed: no automatic "
     "initial guess: found the automatic initial guess needs a biped: two "
     "2-link legs from P0 to the tip, mirrored and reversed (model "
     "'seed_biped' has 3 links with mirror_reversed: true between P0 and its "
     "tip link; the four leg links need it, docs/model.md); allowed: a biped "
     "model (docs/model.md)"},
    {"a tip link short of the swing leg's end",
     "model:\n  preset: seed_biped\n  tip_link: left_thigh\n",
     "test.yaml:3:13: model.tip_link: no automatic initial guess: found the "
     "automatic initial guess needs the tip link at the end of the two legs "
     "(model 'seed_biped' has its 4 links with mirror_reversed: true, 3 of "
     "them between P0 and tip link 'left_thigh'); allowed: a biped model "
     "(docs/model.md)"},
    {"unknown preset", "model:\n  preset: seed_bipd\n",
     "test.yaml:2:11: model.preset: value not allowed: found 'seed_bipd'; "
     "allowed: seed_biped | five_link_biped (did you mean 'seed_biped'?)"},
    {"model without tip link",
     "model:\n  links:\n    - {name: a, parent: root, length: 1, mass: 1, "
     "mass_position: 0.5}\n",
     "test.yaml:1:1: model.tip_link: missing required key: found nothing; "
     "allowed: the name of the link that carries the swing foot (required "
     "when model.links defines the model) (to change links of the default "
     "model instead, add 'preset: seed_biped')"},
    {"link without mass",
     "model:\n  tip_link: a\n  links:\n    - {name: a, parent: root, length: "
     "1, mass_position: 0.5}\n",
     "test.yaml:4:7: model.links.a.mass: missing required key: found "
     "nothing; allowed: a number in [0, 1000000] (kg)"},
    {"mass off the link",
     "model:\n  tip_link: a\n  links:\n    - {name: a, parent: root, length: "
     "1, mass: 1, mass_position: 1.5}\n",
     "test.yaml:4:66: model.links.a.mass_position: value out of range: found "
     "1.5 > model.links.a.length = 1; allowed: a number in [0, length] (m)"},
    {"link shortened below its mass by a case",
     "model:\n  preset: five_link_biped\n  links:\n    - {name: trunk, "
     "mass_position: 0.5}\ncases:\n  - id: A\n  - id: B\n    model: {links: "
     "[{name: trunk, length: 0.4}]}\n",
     "test.yaml:8:43: model.links.trunk.length: value out of range in case "
     "'B': found 0.4 < model.links.trunk.mass_position = 0.5; allowed: a "
     "number >= mass_position (m)"},
    {"unknown parent",
     "model:\n  tip_link: b\n  links:\n    - {name: a, parent: root, length: "
     "1, mass: 1, mass_position: 0.5}\n    - {name: b, parent: aa, length: 1, "
     "mass: 1, mass_position: 0.5}\n",
     "test.yaml:5:25: model.links.b.parent: unknown link: found 'aa'; "
     "allowed: root or a link name: a (did you mean 'a'?)"},
    {"parent listed after its link",
     "model:\n  tip_link: b\n  links:\n    - {name: a, parent: b, length: "
     "1, mass: 1, mass_position: 0.5}\n    - {name: b, parent: root, length: "
     "1, mass: 1, mass_position: 0.5}\n",
     "test.yaml:4:25: model.links.a.parent: a parent must come before its "
     "link: found 'b', listed after it; allowed: root"},
    {"link its own parent",
     "model:\n  tip_link: a\n  links:\n    - {name: a, parent: a, length: "
     "1, mass: 1, mass_position: 0.5}\n",
     "test.yaml:4:25: model.links.a.parent: a parent must come before its "
     "link: found 'a', the link itself; allowed: root"},
    {"mirror that does not name its link back",
     "model:\n  preset: seed_biped\n  links:\n    - {name: right_shank, "
     "mirror: left_thigh}\n",
     "test.yaml:4:35: model.links.right_shank.mirror: invalid model: found "
     "'right_shank' mirrors 'left_thigh', whose mirror is 'right_thigh'; "
     "allowed: links that name each other as mirror"},
    {"reversed without a mirror",
     "model:\n  preset: seed_biped\n  links:\n    - {name: right_shank, "
     "mirror: none}\n    - {name: left_shank, mirror: none}\n",
     "test.yaml:4:35: model.links.right_shank.mirror_reversed: invalid "
     "model: found mirror_reversed: true on a link without a mirror; "
     "allowed: mirror_reversed: true only with another link as mirror"},
    {"reversed onto itself",
     "model:\n  preset: five_link_biped\n  links:\n    - {name: trunk, "
     "mirror: trunk, mirror_reversed: true}\n",
     "test.yaml:4:53: model.links.trunk.mirror_reversed: invalid model: "
     "found mirror_reversed: true on a link that is its own mirror; allowed: "
     "mirror_reversed: true only with another link as mirror"},
    {"root link attached to its parent's proximal joint",
     "model:\n  tip_link: a\n  links:\n    - {name: a, parent: root, length: "
     "1, mass: 1, mass_position: 0.5, attach_to_parent_proximal: true}\n",
     "test.yaml:4:98: model.links.a.attach_to_parent_proximal: invalid "
     "model: found attach_to_parent_proximal: true on a root link (parent: "
     "root); allowed: attach_to_parent_proximal: true only on a link whose "
     "parent is a link (a root link's joint is P0 either way)"},
    {"preset root link attached in a case",
     "cases:\n  - id: A\n  - id: B\n    model:\n      links:\n        - "
     "{name: right_shank, attach_to_parent_proximal: true}\n",
     "test.yaml:6:58: model.links.right_shank.attach_to_parent_proximal: "
     "invalid model in case 'B': found attach_to_parent_proximal: true on a "
     "root link (parent: root); allowed: attach_to_parent_proximal: true only "
     "on a link whose parent is a link (a root link's joint is P0 either "
     "way)"},
    {"preset link attached to its parent's proximal joint made a root",
     "model:\n  preset: five_link_biped\n  links:\n    - {name: left_thigh, "
     "parent: root}\n",
     "test.yaml:4:34: model.links.left_thigh.attach_to_parent_proximal: "
     "invalid model: found attach_to_parent_proximal: true on a root link "
     "(parent: root); allowed: attach_to_parent_proximal: true only on a "
     "link whose parent is a link (a root link's joint is P0 either way) "
     "(the preset sets it: add attach_to_parent_proximal: false beside "
     "parent: root)"},
    {"legs of unequal length",
     "model:\n  preset: seed_biped\n  links:\n    - {name: left_shank, "
     "length: 0.5}\n",
     "test.yaml:4:34: model.links.left_shank.length: invalid model: found "
     "0.5, its mirror 'right_shank' 0.4; allowed: the length of its mirror "
     "link (a symmetric gait needs equal legs)"},
    {"Latin-1 byte", "description: caf\xe9\n",
     "test.yaml:1:17: not a text file: found byte 0xE9, which is not UTF-8; "
     "allowed: UTF-8 text (YAML 1.2)"},
    {"override of an unknown link",
     "model:\n  preset: seed_biped\n  links:\n    - {name: right_shin, mass: "
     "3}\n",
     "test.yaml:4:14: model.links[0].name: unknown link: found "
     "'right_shin'; allowed: a link of the model: right_shank, right_thigh, "
     "left_thigh, left_shank (did you mean 'right_shank'?)"},
    {"negative link mass",
     "model:\n  preset: seed_biped\n  links:\n    - {name: right_shank, "
     "mass: -3}\n",
     "test.yaml:4:33: model.links.right_shank.mass: value out of range: "
     "found -3; allowed: a number in [0, 1000000] (kg)"},
    // A link's keys are named by the link's name, as the file names the
    // link and as sweeps and --set write them; only an entry whose name
    // is the problem is named by its position.
    {"link without a name",
     "model:\n  preset: seed_biped\n  links:\n    - {mass: 3}\n",
     "test.yaml:4:7: model.links[0].name: missing required key: found a "
     "link without a name; allowed: name: letters, digits, '_' and '-'"},
    {"link named twice",
     "model:\n  preset: seed_biped\n  links:\n    - {name: right_shank, "
     "name: left_shank}\n",
     "test.yaml:4:27: model.links[0].name: duplicate key: found 'name' "
     "again (first at line 4, column 8); allowed: each key once per map"},
    {"unknown key in a link",
     "model:\n  preset: seed_biped\n  links:\n    - {name: right_shank, "
     "mas: 3}\n",
     "test.yaml:4:27: model.links.right_shank.mas: unknown key: found 'mas'; "
     "allowed: name, parent, length, mass, mass_position, inertia, "
     "joint_min, joint_max, mirror, mirror_reversed, "
     "attach_to_parent_proximal (did you mean 'mass'?)"},
    {"duplicate key in a link",
     "model:\n  preset: seed_biped\n  links:\n    - {name: right_shank, "
     "mass: 1, mass: 2}\n",
     "test.yaml:4:36: model.links.right_shank.mass: duplicate key: found "
     "'mass' again (first at line 4, column 27); allowed: each key once per "
     "map"},
    {"bad bool in a link",
     "model:\n  preset: five_link_biped\n  links:\n    - {name: trunk, "
     "mirror_reversed: yes}\n",
     "test.yaml:4:38: model.links.trunk.mirror_reversed: wrong type: found "
     "'yes'; allowed: true or false"},
    {"link value out of range in a case",
     "cases:\n  - id: A\n  - id: B\n    model:\n      links:\n        - "
     "{name: right_thigh, inertia: -1}\n",
     "test.yaml:6:40: cases[1].model.links.right_thigh.inertia: value out of "
     "range: found -1; allowed: a number in [0, 1000000] (kg m^2)"},
    {"unknown mirror in a case",
     "cases:\n  - id: A\n    model:\n      links:\n        - {name: "
     "right_shank, mirror: left_shin}\n",
     "test.yaml:5:39: cases[0].model.links.right_shank.mirror: unknown link: "
     "found 'left_shin'; allowed: none or a link name: right_shank, "
     "right_thigh, left_thigh, left_shank (did you mean 'left_shank'?)"},
    {"unknown preset in a case",
     "cases:\n  - id: A\n    model: {preset: five_link}\n",
     "test.yaml:3:21: cases[0].model.preset: value not allowed: found "
     "'five_link'; allowed: seed_biped | five_link_biped"},
    {"swept link missing from one case's preset",
     "model:\n  preset: five_link_biped\nsweep:\n  grid:\n    "
     "model.links.trunk.mass: [1, 2]\ncases:\n  - id: A\n  - id: B\n    "
     "model: {preset: seed_biped}\n",
     "test.yaml:5:5: sweep.grid.model.links.trunk.mass: unknown key: "
     "found 'model.links.trunk.mass' for cases[1]; allowed: a numeric key of "
     "every case's model (did you mean 'model.links.left_shank.mass'?)"},
    {"unclosed double quote", "description: \"abc\ntask:\n  period: 0.5\n",
     "test.yaml:1:14: description: YAML syntax error: found a \" that is "
     "never closed; allowed: a quoted string closed on the same line or a "
     "later one"},
    {"unclosed single quote", "name: 'it''s\n",
     "test.yaml:1:7: name: YAML syntax error: found a ' that is never "
     "closed; allowed: a quoted string closed on the same line or a later "
     "one"},
    {"preset link changed twice",
     "model:\n  preset: seed_biped\n  links:\n    - {name: right_shank, "
     "mass: 1}\n    - {name: right_shank, mass: 2}\n",
     "test.yaml:5:14: model.links[1].name: duplicate link name: found "
     "'right_shank' again; allowed: each preset link once in model.links"},
    {"negative gravity", "model:\n  gravity: -9.81\n",
     "test.yaml:2:12: model.gravity: value out of range: found -9.81; "
     "allowed: a number in [0.01, 1000] (m/s^2; f0 and COT divide by it)"},
    {"zero gravity", "model:\n  gravity: 0\n",
     "test.yaml:2:12: model.gravity: value out of range: found 0; "
     "allowed: a number in [0.01, 1000] (m/s^2; f0 and COT divide by it)"},
    {"top-level change of a link's structure with a case that switches "
     "preset",
     "model:\n  preset: five_link_biped\n  links:\n    - {name: left_thigh, "
     "attach_to_parent_proximal: false}\ncases:\n  - id: A\n  - {id: B, "
     "model: {preset: five_link_biped}}\n",
     "test.yaml:4:53: model.links.left_thigh.attach_to_parent_proximal: not "
     "carried to cases[1].model: found a top-level change of the link's "
     "structure, while the case switches to preset 'five_link_biped'; "
     "allowed: structure keys in the case entry that switches preset "
     "(top-level overrides of numeric fields carry)"},
    {"top-level override of a link a case's preset lacks",
     "model:\n  preset: five_link_biped\n  links:\n    - {name: trunk, "
     "mass: 10}\ncases:\n  - id: A\n  - {id: B, model: {preset: "
     "seed_biped}}\n",
     "test.yaml:4:27: model.links.trunk.mass: unknown link in cases[1].model: "
     "found 'trunk', which preset 'seed_biped' lacks; allowed: top-level "
     "overrides of links every case's preset has (or set the link in the "
     "case entries)"},
    {"gravity that overflows f0's scale", "model:\n  gravity: 1e300\n",
     "test.yaml:2:12: model.gravity: value out of range: found 1e300; "
     "allowed: a number in [0.01, 1000] (m/s^2; f0 and COT divide by it)"},
    {"mass that overflows f0's scale",
     "model:\n  preset: seed_biped\n  links:\n    - {name: right_shank, "
     "mass: 1e300}\n",
     "test.yaml:4:33: model.links.right_shank.mass: value out of range: "
     "found 1e300; allowed: a number in [0, 1000000] (kg)"},
    {"joint limit that overflows the KKT matrix",
     "model:\n  preset: seed_biped\n  links:\n    - {name: right_shank, "
     "joint_max: 1e300}\n",
     "test.yaml:4:38: model.links.right_shank.joint_max: value out of range: "
     "found 1e300; allowed: a number in [-10000, 10000] or .inf/-.inf "
     "(rad)"},
    {"total mass below f0's scale",
     "model:\n  preset: seed_biped\n  links:\n"
     "    - {name: right_shank, mass: 1e-300}\n"
     "    - {name: left_shank, mass: 1e-300}\n"
     "    - {name: right_thigh, mass: 1e-300}\n"
     "    - {name: left_thigh, mass: 1e-300}\n",
     "test.yaml:1:1: model: invalid model: found a total mass of 4e-300 kg; "
     "allowed: a total mass of at least 1e-06 kg"},
    {"massless model",
     "model:\n  preset: seed_biped\n  links:\n"
     "    - {name: right_shank, mass: 0}\n"
     "    - {name: left_shank, mass: 0}\n"
     "    - {name: right_thigh, mass: 0}\n"
     "    - {name: left_thigh, mass: 0}\n",
     "test.yaml:1:1: model: invalid model: found a total mass of 0 kg; "
     "allowed: a total mass of at least 1e-06 kg"},
    {"clearance beyond any link's reach", "task:\n  clearance_height: 1e6\n",
     "test.yaml:2:21: task.clearance_height: value out of range: found 1e6; "
     "allowed: a number in [0, 100] (m)"},
    {"a tagged value", "task:\n  period: !!float 0.5\n",
     "test.yaml:2:11: task.period: wrong type: found '0.5' tagged !!float "
     "(write values without tags); allowed: a number >= 0.001 (s)"},
    {"a tab-indented comment before an error elsewhere",
     "task:\n\t# note\n  period: [0.5\n",
     "test.yaml:4:1: YAML syntax error: end of sequence flow not found; "
     "allowed: well-formed YAML (https://yaml.org/spec/1.2/)"},
    {"a tab that indents a key", "task:\n\tperiod: 0.5\n",
     "test.yaml:2:1: YAML syntax error: a tab in the indentation; allowed: "
     "spaces to indent (YAML does not allow tabs)"},
    {"period below a millisecond", "task:\n  period: 1e-300\n",
     "test.yaml:2:11: task.period: value out of range: found 1e-300; "
     "allowed: a number >= 0.001 (s)"},
    {"bound relaxation that lets IPOPT leave the step's domain",
     "solver:\n  ipopt_bound_relax_factor: 0.3\n",
     "test.yaml:2:29: solver.ipopt_bound_relax_factor: value out of range: "
     "found 0.3; allowed: a number in [0, 0.0001]"},
    {"integer too large in exponent form", "task:\n  num_nodes: 1e6\n",
     "test.yaml:2:14: task.num_nodes: value out of range: found 1e6; "
     "allowed: an integer in [4, 100000]"},
    {"aliases that expand without bound",
     "a0: &a0 [x, x, x, x, x, x, x, x, x]\n"
     "a1: &a1 [*a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0]\n"
     "a2: &a2 [*a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1]\n"
     "a3: &a3 [*a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2]\n"
     "a4: &a4 [*a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3]\n"
     "a5: &a5 [*a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4]\n"
     "a6: &a6 [*a5, *a5, *a5, *a5, *a5, *a5, *a5, *a5, *a5]\n"
     "a7: &a7 [*a6, *a6, *a6, *a6, *a6, *a6, *a6, *a6, *a6]\n"
     "a8: &a8 [*a7, *a7, *a7, *a7, *a7, *a7, *a7, *a7, *a7]\n"
     "a9: &a9 [*a8, *a8, *a8, *a8, *a8, *a8, *a8, *a8, *a8]\n"
     "a10: [*a9, *a9, *a9, *a9, *a9, *a9, *a9, *a9, *a9]\n",
     "test.yaml:1:25: a6[2][1][8][7][4][6][5]: document too large: found "
     "more than 2000000 "
     "values once its aliases are expanded; allowed: aliases that expand to "
     "fewer values"},
    {"unknown sweep key", "sweep:\n  grid:\n    task.perod: [0.4]\n",
     "test.yaml:3:5: sweep.grid.task.perod: unknown key: found "
     "'task.perod'; allowed: a numeric key of docs/config.md (task.period, "
     "contact.mu_static, model.links.<link>.mass, ...) (did you mean "
     "'task.period'?)"},
    {"non-numeric sweep key", "sweep:\n  grid:\n    solver.backend: [sqp]\n",
     "test.yaml:3:5: sweep.grid.solver.backend: not a numeric key: found "
     "'solver.backend'; allowed: a numeric key of docs/config.md "
     "(task.period, contact.mu_static, model.links.<link>.mass, ...)"},
    {"swept study key", "sweep:\n  grid:\n    output.dir: [1]\n",
     "test.yaml:3:5: sweep.grid.output.dir: not a numeric key: found "
     "'output.dir'; allowed: a numeric key of docs/config.md "
     "(task.period, contact.mu_static, model.links.<link>.mass, ...)"},
    {"sweep value out of range",
     "sweep:\n  grid:\n    task.period: [0.4, -0.5]\n",
     "test.yaml:3:24: sweep.grid.task.period[1]: value out of range: found "
     "-0.5; allowed: a number >= 0.001 (s)"},
    {"empty sweep list", "sweep:\n  grid:\n    task.period: []\n",
     "test.yaml:3:18: sweep.grid.task.period: wrong type: found an empty "
     "list; allowed: a non-empty list of numbers"},
    {"empty sweep grid", "sweep:\n  grid: {}\n",
     "test.yaml:2:9: sweep.grid: wrong type: found an empty map; allowed: a "
     "map of numeric key paths to non-empty lists"},
    {"zip length mismatch",
     "sweep:\n  zip:\n    task.period: [0.4, 0.5]\n    task.sl_guess: "
     "[0.3]\n",
     "test.yaml:4:20: sweep.zip.task.sl_guess: list length mismatch: found 1 "
     "values; allowed: as many values as sweep.zip.task.period (2)"},
    {"key in grid and zip",
     "sweep:\n  grid:\n    task.period: [0.4]\n  zip:\n    task.period: "
     "[0.5]\n",
     "test.yaml:5:5: sweep.zip.task.period: duplicate key: found "
     "'task.period' again (also in sweep.grid); allowed: each key swept "
     "once"},
    {"swept key also set by a case",
     "cases:\n  - {id: A, task: {period: 0.4}}\nsweep:\n  grid:\n    "
     "task.period: [0.5]\n",
     "test.yaml:5:19: sweep.grid.task.period: key both swept and set by a "
     "case: found 'task.period' also set in cases[0]; allowed: a key either "
     "in the sweep or in the cases list"},
    {"swept friction violating mu_dynamic",
     "sweep:\n  grid:\n    contact.mu_static: [0.8, 0.4]\n",
     "test.yaml:3:30: contact.mu_static: value out of range in case "
     "'case-001': found 0.4 < contact.mu_dynamic = 0.6; allowed: a number >= "
     "contact.mu_dynamic"},
    {"a case's own nodes below the file's control points",
     "task: {num_control_points: 9}\ncases:\n  - id: a\n  - id: b\n"
     "    task: {num_nodes: 7}\n",
     "test.yaml:5:23: task.num_nodes: value out of range in case 'b': found "
     "7 < task.num_control_points = 9; allowed: an integer >= "
     "task.num_control_points"},
    {"a swept node count below the file's control points",
     "task:\n  num_control_points: 8\nsweep:\n  grid:\n"
     "    task.num_nodes: [12, 7]\n",
     "test.yaml:5:26: task.num_nodes: value out of range in case "
     "'case-001': found 7 < task.num_control_points = 8; allowed: an integer "
     ">= task.num_control_points"},
    {"duplicate case id", "cases:\n  - id: A\n  - id: A\n",
     "test.yaml:3:9: cases[1].id: duplicate case id: found 'A' again; "
     "allowed: a unique id per case"},
    {"case id of an unnamed case", "cases: [{id: case-001}, {}, {}]\n",
     "test.yaml:1:14: cases[0].id: duplicate case id: found 'case-001' again "
     "(the id given to cases[1], which has none); allowed: a unique id per "
     "case; unnamed cases are numbered case-000, case-001, ... in order"},
    {"case id too long for the sweep's suffix",
     "sweep:\n  grid:\n    task.period: [0.4, 0.5]\ncases:\n  - id: "
     "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa\n",
     "test.yaml:5:9: cases[0].id: value not allowed: found "
     "'aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa', 62 "
     "characters, with the sweep's suffix ('-000') over 64; allowed: an id "
     "of at most 60 characters in a study with a sweep"},
    {"case id with a slash", "cases:\n  - id: a/b\n",
     "test.yaml:2:9: cases[0].id: value not allowed: found 'a/b'; allowed: 1 "
     "to 64 of letters, digits, '_', '-', '.', other than '.' and '..'"},
    {"case id '..'", "cases:\n  - id: ..\n",
     "test.yaml:2:9: cases[0].id: value not allowed: found '..'; allowed: 1 "
     "to 64 of letters, digits, '_', '-', '.', other than '.' and '..'"},
    {"empty cases list", "cases: []\n",
     "test.yaml:1:8: cases: wrong type: found an empty list; allowed: a "
     "non-empty list of case overrides"},
    {"unknown key in a case", "cases:\n  - {id: A, tsk: {period: 0.4}}\n",
     "test.yaml:2:13: cases[0].tsk: unknown key: found 'tsk'; allowed: id, "
     "model, task, contact, continuation, solver, output (did you mean "
     "'task'?)"},
    {"case value out of range", "cases:\n  - {id: A, task: {period: -1}}\n",
     "test.yaml:2:28: cases[0].task.period: value out of range: found -1; "
     "allowed: a number >= 0.001 (s)"},
    {"bad warm_start", "warm_start: 1\n",
     "test.yaml:1:13: warm_start: wrong type: found '1'; allowed: true or "
     "false"},
    {"complex key", "? [a, b]\n: 1\n",
     "test.yaml:1:3: wrong type: found a list as a key; allowed: a plain key "
     "name"},
};

TEST(ConfigLoaderTest, EveryBadConfigGivesItsExactMessage) {
  for (const BadConfig& bad : kBadConfigs) {
    EXPECT_EQ(LoadError(bad.yaml), bad.message) << "config: " << bad.name;
  }
}

TEST(ConfigLoaderTest, BytesYamlDoesNotAllowAreRefusedWhereTheyAre) {
  EXPECT_EQ(LoadError(std::string("task:\n  period: 0.5\0\n", 21)),
            "test.yaml:2:14: not a text file: found a NUL byte; allowed: "
            "UTF-8 text (YAML 1.2)");
  EXPECT_EQ(LoadError("name: a\x01\n"),
            "test.yaml:1:8: not a text file: found control character 0x01; "
            "allowed: UTF-8 text (YAML 1.2)");
  // An overlong form and a surrogate are not UTF-8 either; a BOM and
  // multi-byte characters are.
  EXPECT_NE(LoadError("description: \xc0\xaf\n").find("byte 0xC0"),
            std::string::npos);
  EXPECT_NE(LoadError("description: \xed\xa0\x80\n").find("byte 0xED"),
            std::string::npos);
  EXPECT_EQ(LoadError("\xef\xbb\xbf"
                      "description: \"\xc3\xa9\xe2\x82\xac"
                      "\xf0\x9f\x9a\xb6\"\n"),
            "(no error)");
  // Messages come out on one line, whatever the value holds.
  const std::string message = LoadError("name: \"a\\nb\"\n");
  EXPECT_NE(message.find("name: value not allowed"), std::string::npos)
      << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(ConfigLoaderTest, ErrorFieldsMatchTheMessage) {
  try {
    LoadStudyFromString("task:\n  period: -0.4\n", "x.yaml", {});
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.location().source, "x.yaml");
    EXPECT_EQ(error.location().line, 2);
    EXPECT_EQ(error.location().column, 11);
    EXPECT_EQ(error.key_path(), "task.period");
    EXPECT_EQ(error.problem(), "value out of range");
    EXPECT_EQ(error.found(), "-0.4");
    EXPECT_EQ(error.allowed(), "a number >= 0.001 (s)");
  }
}

TEST(ConfigLoaderTest, BadOverridesGiveTheirExactMessage) {
  const std::string table1 =
      "cases:\n  - {id: A, task: {period: 0.4}}\n  - {id: B, task: {period: "
      "0.5}}\n";
  EXPECT_EQ(LoadError("{}", {"task.num_nodes=-3"}),
            "--set task.num_nodes=-3: task.num_nodes: value out of range: "
            "found -3; allowed: an integer in [4, 100000]");
  EXPECT_EQ(LoadError("{}", {"description=\xff\xfe"}),
            "--set description=\\xFF\\xFE: not a text value: found bytes "
            "that are not UTF-8 text, or control characters (shown as "
            "\\xHH); allowed: UTF-8 text");
  EXPECT_EQ(LoadError("{}", {"foo"}),
            "--set foo: malformed override: found \"foo\"; allowed: "
            "key.path=value");
  EXPECT_EQ(LoadError("{}", {"task.perod=1"}),
            "--set task.perod=1: task.perod: unknown key: found 'task.perod'; "
            "allowed: a key of docs/config.md (did you mean 'task.period'?)");
  EXPECT_EQ(LoadError("{}", {"task.mu_static=0.5"}),
            "--set task.mu_static=0.5: task.mu_static: unknown key: found "
            "'task.mu_static'; allowed: a key of docs/config.md (did you mean "
            "'contact.mu_static'?)");
  EXPECT_EQ(LoadError("{}", {"model.preset=five_link_biped"}),
            "--set model.preset=five_link_biped: model.preset: a key only the "
            "config file sets: found 'model.preset'; allowed: the model's "
            "structure (preset, name, tip_link, the links and their parent "
            "and mirror) in the model section; --set and sweeps change "
            "numbers and options");
  for (const char* key : {"cases", "sweep", "sweep.grid.task.period"}) {
    EXPECT_EQ(LoadError("{}", {std::string(key) + "=[0.4]"}),
              "--set " + std::string(key) + "=[0.4]: " + key +
                  ": a key only the config file sets: found '" + key +
                  "'; allowed: a case's key (task.period, solver.backend, "
                  "...) or the study's name, description, warm_start or "
                  "output.dir; cases and sweeps are written in the config "
                  "file");
  }
  // A rule between keys that an override breaks points at the override.
  EXPECT_EQ(LoadError("task:\n  min_speed: 0.5\n", {"task.period=10"})
                .rfind("--set task.period=10: ", 0),
            0u);
  EXPECT_EQ(LoadError("{}", {"task.period="}),
            "--set task.period=: task.period: wrong type: found nothing "
            "(null); allowed: a number >= 0.001 (s)");
  EXPECT_EQ(LoadError(table1, {"task.period=0.7"}),
            "--set task.period=0.7: task.period: cannot override a key that "
            "varies between cases: found 'task.period' set by cases[1]; "
            "allowed: a key that the cases list and the sweep leave alone "
            "(edit the config instead)");
}

TEST(ConfigLoaderTest, MissingUnreadableAndEmptyFiles) {
  const std::string dir = ::testing::TempDir() + "/config_loader_files";
  std::filesystem::create_directories(dir);
  const std::string missing = dir + "/missing.yaml";
  try {
    LoadStudy(missing, {});
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_EQ(std::string(error.what()),
              missing +
                  ": cannot read file: found No such file or directory; "
                  "allowed: a readable YAML file");
  }
  const std::string empty = dir + "/empty.yaml";
  std::ofstream(empty).close();
  try {
    LoadStudy(empty, {});
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.problem(), "empty file");
    EXPECT_EQ(error.location().source, empty);
  }
  try {
    LoadStudy(dir, {});  // a folder is not a readable file
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_EQ(std::string(error.what()),
              dir +
                  ": cannot read file: found a directory; "
                  "allowed: a readable YAML file");
  }
  try {
    LoadStudy("/dev/zero", {});  // endless: must not be read
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_EQ(std::string(error.what()),
              "/dev/zero: cannot read file: found not a regular file; "
              "allowed: a readable YAML file");
  }
  const std::string large = dir + "/large.yaml";
  {
    std::ofstream out(large);
    const std::string comment(1023, '#');
    for (int line = 0; line < 17 * 1024; ++line) out << comment << "\n";
  }
  try {
    LoadStudy(large, {});
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    EXPECT_EQ(std::string(error.what()),
              large +
                  ": file too large: found 17825792 bytes; allowed: at most "
                  "16777216 bytes");
  }
}

TEST(ConfigLoaderTest, DeepNestingIsReportedAsSuchAtEveryDepth) {
  // Below yaml-cpp's own recursion limit the loader's walk reports it;
  // beyond it, yaml-cpp's limit does, in the same words.
  for (int depth : {100, 600}) {
    const std::string yaml =
        "task: " + std::string(depth, '[') + std::string(depth, ']') + "\n";
    const std::string message = LoadError(yaml);
    EXPECT_NE(message.find(": nested too deeply: found more than 64 levels"),
              std::string::npos)
        << depth << ": " << message;
    // The key path is shortened, not 64 entries long.
    EXPECT_LT(message.size(), 250u) << message;
  }
}

// An alias inside the node it names would nest forever.
TEST(ConfigLoaderTest, ARecursiveAliasIsNamedSo) {
  EXPECT_EQ(LoadError("task: &t {period: *t}\n"),
            "test.yaml:1:7: task.period: recursive alias: found an alias "
            "inside the node it names; allowed: aliases of nodes outside "
            "themselves");
  // The same node twice, neither inside the other, is no recursion.
  EXPECT_EQ(LoadStudyFromString("contact: &c {mu_static: 0.7}\ncases:\n"
                                "  - {id: A, contact: *c}\n",
                                "test.yaml", {})
                .cases[0]
                .options.contact.mu_static,
            0.7);
}

TEST(ConfigLoaderTest, QuotesWithEscapedQuotesInsideAreClosed) {
  const Study study = LoadStudyFromString(
      "name: 'q'\ndescription: \"a \\\" b 'it''s'\"\n", "test.yaml", {});
  EXPECT_EQ(study.name, "q");
  EXPECT_EQ(study.description, "a \" b 'it''s'");
  EXPECT_EQ(LoadStudyFromString("name: q\ndescription: 'it''s \"x\"'\n",
                                "test.yaml", {})
                .description,
            "it's \"x\"");
}

TEST(ConfigLoaderTest, IntegersMayBeWrittenAsWholeReals) {
  const Study study = LoadStudyFromString(
      "task:\n  num_nodes: 21.0\nsolver:\n  max_iterations: 1e3\n", "test.yaml",
      {});
  ASSERT_EQ(study.cases.size(), 1u);
  EXPECT_EQ(study.cases[0].options.task.num_nodes, 21);
  EXPECT_EQ(study.cases[0].options.solver.max_iterations, 1000);
}

TEST(ConfigLoaderTest, Table1ResolvesToItsThreeCases) {
  const Study study = LoadStudy(SourceDir() + "/configs/table1.yaml", {});
  EXPECT_EQ(study.name, "table1");
  EXPECT_EQ(study.output_dir, "results/table1");
  ASSERT_EQ(study.cases.size(), 3u);
  const char* ids[] = {"A", "B", "C"};
  const double periods[] = {0.4, 0.5, 0.6};
  const double guesses[] = {0.3, 0.4, 0.5};
  for (int i = 0; i < 3; ++i) {
    const StudyCase& c = study.cases[i];
    EXPECT_EQ(c.id, ids[i]);
    EXPECT_EQ(c.options.task.period, periods[i]);
    EXPECT_EQ(c.options.task.sl_guess, guesses[i]);
    EXPECT_EQ(c.options.task.min_speed, 0.5);
    EXPECT_EQ(c.options.task.num_nodes, 19);
    EXPECT_EQ(c.options.model.name(), "seed_biped");
    EXPECT_EQ(c.warm_start_source, -1);
    ASSERT_EQ(c.swept.size(), 2u);
    EXPECT_EQ(c.swept[0].key, "task.period");
    EXPECT_EQ(c.swept[1].key, "task.sl_guess");
  }
}

TEST(ConfigLoaderTest, EveryShippedConfigIsValid) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(SourceDir() + "/configs")) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    Study study;
    EXPECT_NO_THROW(study = LoadStudy(entry.path().string(), {}))
        << entry.path();
    EXPECT_TRUE(study.warnings.empty()) << entry.path();
  }
  EXPECT_GE(count, 5);
}

// A key that a case sets may not be overridden by --set, whatever its type:
// a boolean or a choice would otherwise replace the case's value silently.
TEST(ConfigLoaderTest, OverridesOfKeysACaseSetsAreRefusedOfEveryType) {
  const std::string yaml =
      "cases:\n  - id: a\n  - id: b\n    task: {soft_landing: true}\n"
      "    solver: {backend: sqp}\n";
  for (const char* set : {"task.soft_landing=false", "solver.backend=sqp"}) {
    try {
      LoadStudyFromString(yaml, "cases.yaml", {set});
      ADD_FAILURE() << set << " was accepted";
    } catch (const ConfigError& error) {
      EXPECT_NE(std::string(error.what())
                    .find("cannot override a key that varies between cases"),
                std::string::npos)
          << error.what();
    }
  }
  // The boolean is one of the case's swept values, as 1 or 0.
  const Study study = LoadStudyFromString(yaml, "cases.yaml", {});
  ASSERT_EQ(study.cases[1].swept.size(), 1u);
  EXPECT_EQ(study.cases[1].swept[0].key, "task.soft_landing");
  EXPECT_EQ(study.cases[1].swept[0].value, 1.0);
  EXPECT_TRUE(study.cases[0].swept.empty());
}

// The gravity a case sets is one of its swept values, as a link's mass is,
// so that the summary tells the cases apart.
TEST(ConfigLoaderTest, TheGravityACaseSetsIsASweptValue) {
  const Study study = LoadStudyFromString(
      "cases:\n  - id: earth\n  - id: moon\n    model: {gravity: 1.62}\n",
      "moon.yaml", {});
  ASSERT_EQ(study.cases.size(), 2u);
  EXPECT_TRUE(study.cases[0].swept.empty());
  ASSERT_EQ(study.cases[1].swept.size(), 1u);
  EXPECT_EQ(study.cases[1].swept[0].key, "model.gravity");
  EXPECT_EQ(study.cases[1].swept[0].value, 1.62);
}

// Legs whose masses sit in different places are allowed, with one warning
// for all the cases that share the difference.
TEST(ConfigLoaderTest, MirroredLinksThatDifferGiveOneWarningPerDifference) {
  const Study study = LoadStudyFromString(
      "cases:\n"
      "  - id: even\n"
      "  - id: uneven\n"
      "    model:\n"
      "      links:\n"
      "        - {name: left_shank, mass_position: 0.1}\n"
      "sweep: {grid: {model.links.left_shank.mass: [3.0, 3.2, 3.4]}}\n",
      "legs.yaml", {});
  ASSERT_EQ(study.cases.size(), 6u);
  // The masses differ at 3.0 and 3.4 kg, in both cases; at the preset's
  // 3.2 kg the uneven case's mass position is what differs.
  ASSERT_EQ(study.warnings.size(), 2u);
  EXPECT_EQ(study.warnings[0],
            "4 cases (even-000, even-002, uneven-000 and 1 more): links "
            "'right_shank' and 'left_shank' are mirrors but differ in mass: "
            "the legs differ, so the step's symmetry rows describe no periodic "
            "gait of this model (docs/model.md, Mirror data)");
  EXPECT_EQ(study.warnings[1],
            "case uneven-001: links 'right_shank' and 'left_shank' are "
            "mirrors but differ in mass_position (a pair traversed reversed "
            "needs mass_position = length - the mirror's): the legs differ, "
            "so the step's symmetry rows describe no periodic gait of this "
            "model (docs/model.md, Mirror data)");
}

TEST(ConfigLoaderTest, GridIsCartesianFirstKeySlowestWithStableIds) {
  const Study study = LoadStudyFromString(
      "sweep:\n  grid:\n    task.period: [0.4, 0.5]\n    contact.mu_static: "
      "[0.7, 0.8, 0.9]\n",
      "grid.yaml", {});
  ASSERT_EQ(study.cases.size(), 6u);
  EXPECT_EQ(study.name, "grid");
  for (int i = 0; i < 6; ++i) {
    const StudyCase& c = study.cases[i];
    char id[16];
    std::snprintf(id, sizeof(id), "case-%03d", i);
    EXPECT_EQ(c.id, id);
    EXPECT_EQ(c.options.task.period, i < 3 ? 0.4 : 0.5);
    EXPECT_EQ(c.options.contact.mu_static, (i % 3 == 0)   ? 0.7
                                           : (i % 3 == 1) ? 0.8
                                                          : 0.9);
    EXPECT_EQ(c.warm_start_source, -1);  // warm_start is off
  }
}

TEST(ConfigLoaderTest, ZipPairsListsAndWarmStartsChainAlongIt) {
  const Study study = LoadStudyFromString(
      "warm_start: true\nsweep:\n  zip:\n    task.period: [0.4, 0.5, 0.6]\n"
      "    task.sl_guess: [0.3, 0.4, 0.5]\n",
      "zip.yaml", {});
  ASSERT_EQ(study.cases.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(study.cases[i].options.task.period, 0.4 + 0.1 * i);
    EXPECT_NEAR(study.cases[i].options.task.sl_guess, 0.3 + 0.1 * i, 1e-15);
    EXPECT_EQ(study.cases[i].warm_start_source, i - 1);
  }
}

// A case's resolved config names a study of its own, other than the study
// and than its other cases', however long the names.
TEST(ConfigLoaderTest, ResolvedCaseConfigsNameStudiesOfTheirOwn) {
  for (const std::string& name :
       {std::string(64, 'n'), std::string(60, 'm'), std::string(62, 'q') + "-A",
        std::string("s")}) {
    const Study study = LoadStudyFromString(
        "name: " + name + "\ncases:\n  - id: A\n  - id: caseB\n  - id: " +
            std::string(64, 'c') + "\n",
        "long.yaml", {});
    std::set<std::string> names;
    for (const StudyCase& c : study.cases) {
      const Study again =
          LoadStudyFromString(CaseConfigYaml(study, c), "resolved.yaml", {});
      EXPECT_NE(again.name, study.name) << c.id;
      EXPECT_NE(again.output_dir, study.output_dir) << c.id;
      names.insert(again.name);
    }
    EXPECT_EQ(names.size(), study.cases.size()) << name;
  }
}

// A case that switches preset keeps the top level's gravity and link
// overrides, as --set would give it.
TEST(ConfigLoaderTest, ACaseThatSwitchesPresetKeepsTheTopLevelsSettings) {
  const Study study = LoadStudyFromString(
      "model:\n  gravity: 5\n  links:\n    - {name: right_shank, mass: 4}\n"
      "  preset: seed_biped\n"
      "cases:\n  - id: A\n  - id: B\n    model: {preset: five_link_biped}\n",
      "switch.yaml", {});
  ASSERT_EQ(study.cases.size(), 2u);
  for (const StudyCase& c : study.cases) {
    const PlanarModel& model = c.options.model;
    EXPECT_EQ(model.gravity(), 5.0) << c.id;
    for (const Link& link : model.links()) {
      if (link.name == "right_shank") {
        EXPECT_EQ(link.mass, 4.0) << c.id;
      }
      if (link.name == "left_shank") {
        EXPECT_EQ(link.mass, 3.2) << c.id;
      }
    }
  }
  EXPECT_EQ(study.cases[1].options.model.num_links(), 5);
}

// A neighbour is a warm start only where its solution fits: of the case's
// size, or of its coarse grid under grid sequencing (on by default, from
// Table 1's 19 nodes and 9 control points).
TEST(ConfigLoaderTest, WarmStartsChainOnlyWhereTheSolutionFits) {
  const std::string zip = "sweep:\n  zip:\n    task.num_nodes: [19, 23, 23]\n";
  const std::string off = "continuation: {coarse_num_nodes: 0}\n";
  const Study nodes =
      LoadStudyFromString("warm_start: true\n" + off + zip, "nodes.yaml", {});
  EXPECT_EQ(nodes.cases[1].warm_start_source, -1);
  EXPECT_EQ(nodes.cases[2].warm_start_source, 1);
  const Study sequenced =
      LoadStudyFromString("warm_start: true\n" + zip, "sequenced.yaml", {});
  EXPECT_EQ(sequenced.cases[1].warm_start_source, 0);
  EXPECT_EQ(sequenced.cases[2].warm_start_source, 1);
  const std::string cases =
      "cases:\n  - id: A\n"
      "  - {id: B, model: {preset: five_link_biped}}\n"
      "  - {id: C, model: {preset: five_link_biped}, "
      "task: {num_control_points: 10}}\n";
  const Study models = LoadStudyFromString("warm_start: true\n" + off + cases,
                                           "models.yaml", {});
  EXPECT_EQ(models.cases[1].warm_start_source, -1);
  EXPECT_EQ(models.cases[2].warm_start_source, -1);
  // C's coarse grid is B's: 19 nodes and 9 control points, the same model.
  const Study sequenced_models =
      LoadStudyFromString("warm_start: true\n" + cases, "sequenced.yaml", {});
  EXPECT_EQ(sequenced_models.cases[1].warm_start_source, -1);
  EXPECT_EQ(sequenced_models.cases[2].warm_start_source, 1);
  // Another model of the same size (4 x 10 = 5 x 8 control points).
  const Study same_size = LoadStudyFromString(
      "warm_start: true\ncases:\n  - {id: A, task: {num_control_points: 10}}\n"
      "  - {id: B, model: {preset: five_link_biped}, "
      "task: {num_control_points: 8}}\n",
      "same_size.yaml", {});
  EXPECT_EQ(same_size.cases[1].warm_start_source, -1);
  const Study coarse = LoadStudyFromString(
      "warm_start: true\ntask: {num_control_points: 9}\n"
      "continuation: {coarse_num_nodes: 19, coarse_num_control_points: 9}\n"
      "sweep:\n  zip:\n    task.num_nodes: [19, 50]\n",
      "coarse.yaml", {});
  EXPECT_EQ(coarse.cases[1].warm_start_source, 0);
  EXPECT_TRUE(WarmStartFits(coarse.cases[0].options, coarse.cases[1].options));
  EXPECT_FALSE(WarmStartFits(coarse.cases[1].options, coarse.cases[0].options));
  // Options that fail IsValid fit nothing, even at the same sizes.
  WalkingStepOptions invalid = coarse.cases[0].options;
  invalid.task.period = -0.5;
  EXPECT_FALSE(WarmStartFits(coarse.cases[0].options, invalid));
  EXPECT_FALSE(WarmStartFits(invalid, coarse.cases[0].options));
}

TEST(ConfigLoaderTest, NamedCasesWithASweepGetSuffixedIds) {
  const Study study = LoadStudyFromString(
      "cases:\n  - id: A\n    task: {period: 0.4}\n  - task: {period: 0.6}\n"
      "sweep:\n  grid:\n    contact.mu_static: [0.7, 0.9]\n",
      "mixed.yaml", {});
  ASSERT_EQ(study.cases.size(), 4u);
  EXPECT_EQ(study.cases[0].id, "A-000");
  EXPECT_EQ(study.cases[1].id, "A-001");
  EXPECT_EQ(study.cases[2].id, "case-002");
  EXPECT_EQ(study.cases[3].id, "case-003");
  EXPECT_EQ(study.cases[3].options.task.period, 0.6);
  EXPECT_EQ(study.cases[3].options.contact.mu_static, 0.9);
}

TEST(ConfigLoaderTest, LoadingIsDeterministic) {
  const std::string yaml =
      "sweep:\n  grid:\n    task.period: [0.4, 0.5]\n    model.links."
      "right_shank.mass: [3, 4]\n";
  const Study a = LoadStudyFromString(yaml, "d.yaml", {});
  const Study b = LoadStudyFromString(yaml, "d.yaml", {});
  ASSERT_EQ(a.cases.size(), b.cases.size());
  for (size_t i = 0; i < a.cases.size(); ++i) {
    EXPECT_EQ(a.cases[i].id, b.cases[i].id);
    EXPECT_EQ(CaseConfigJson(a.cases[i]), CaseConfigJson(b.cases[i]));
  }
  EXPECT_EQ(a.cases[3].options.model.links()[0].mass, 4.0);
}

TEST(ConfigLoaderTest, PresetLinkOverridesAndSetOverrides) {
  const Study study = LoadStudyFromString(
      "model:\n  preset: five_link_biped\n  links:\n    - {name: trunk, mass: "
      "15}\n",
      "m.yaml",
      {"model.links.trunk.length=0.7", "task.num_nodes=25",
       "solver.backend=sqp", "warm_start=true", "name=renamed"});
  ASSERT_EQ(study.cases.size(), 1u);
  const PlanarModel& model = study.cases[0].options.model;
  EXPECT_EQ(model.name(), "five_link_biped");
  const int trunk = 2;
  EXPECT_EQ(model.links()[trunk].name, "trunk");
  EXPECT_EQ(model.links()[trunk].mass, 15.0);
  EXPECT_EQ(model.links()[trunk].length, 0.7);
  EXPECT_EQ(study.cases[0].options.task.num_nodes, 25);
  EXPECT_TRUE(study.warm_start);
  EXPECT_EQ(study.name, "renamed");
  EXPECT_EQ(study.output_dir, "results/renamed");
}

// The SQP's own keys reach the solver options of every case, from the file
// and from --set.
TEST(ConfigLoaderTest, SqpKeysReachTheSolverOptions) {
  const char* yaml = "solver:\n  qp_shortcut_stall_repairs: 0\n";
  Study study = LoadStudyFromString(yaml, "s.yaml", {});
  ASSERT_EQ(study.cases.size(), 1u);
  EXPECT_EQ(study.cases[0].options.solver.qp_shortcut_stall_repairs, 0);
  study = LoadStudyFromString(yaml, "s.yaml",
                              {"solver.qp_shortcut_stall_repairs=7"});
  EXPECT_EQ(study.cases[0].options.solver.qp_shortcut_stall_repairs, 7);
  study = LoadStudyFromString(yaml, "s.yaml",
                              {"solver.ipopt_bound_relax_factor=0"});
  EXPECT_EQ(study.cases[0].options.solver.ipopt_bound_relax_factor, 0.0);
}

TEST(ConfigLoaderTest, ExplicitModelDefinition) {
  const Study study = LoadStudyFromString(
      "model:\n  name: moon_biped\n  tip_link: d\n  gravity: 1.62\n  links:\n"
      "    - {name: a, parent: root, length: 0.5, mass: 2, mass_position: "
      "0.25, joint_min: -1, joint_max: .inf, mirror: d, mirror_reversed: "
      "true}\n"
      "    - {name: b, parent: a, length: 0.4, mass: 1, mass_position: 0.2, "
      "inertia: 0.01, mirror: c, mirror_reversed: true}\n"
      "    - {name: c, parent: b, length: 0.4, mass: 1, mass_position: 0.2, "
      "mirror: b, mirror_reversed: true}\n"
      "    - {name: d, parent: c, length: 0.5, mass: 2, mass_position: 0.25, "
      "mirror: a, mirror_reversed: true}\n",
      "p.yaml", {});
  const PlanarModel& model = study.cases[0].options.model;
  EXPECT_EQ(model.name(), "moon_biped");
  ASSERT_EQ(model.num_links(), 4);
  EXPECT_EQ(model.tip_link(), 3);
  EXPECT_EQ(model.gravity(), 1.62);
  EXPECT_EQ(model.links()[1].parent, 0);
  EXPECT_EQ(model.links()[0].joint_min, -1.0);
  EXPECT_TRUE(std::isinf(model.links()[0].joint_max));
  EXPECT_EQ(model.links()[1].inertia, 0.01);
  EXPECT_EQ(model.links()[2].mirror, 1);
  EXPECT_TRUE(model.links()[3].mirror_reversed);
}

TEST(ConfigLoaderTest, ResolvedCaseConfigReloadsToTheSameCase) {
  const Study study = LoadStudyFromString(
      "name: rt\nmodel:\n  preset: five_link_biped\ntask: {clearance_height: "
      "0.02}\nsolver: {hessian: quasi_newton, tolerance: 1.25e-7}\n"
      "sweep:\n  grid:\n    task.period: [0.1, 0.30000000000000004]\n",
      "rt.yaml", {});
  for (const StudyCase& c : study.cases) {
    const std::string yaml = CaseConfigYaml(study, c);
    const Study again = LoadStudyFromString(yaml, "resolved.yaml", {});
    ASSERT_EQ(again.cases.size(), 1u);
    EXPECT_EQ(again.cases[0].id, c.id);
    // A study of its own, so that its default folder is not the study's.
    EXPECT_EQ(again.name, study.name + "-" + c.id);
    EXPECT_EQ(CaseConfigJson(again.cases[0]), CaseConfigJson(c)) << yaml;
    // The five-link biped's swing thigh hangs from the hip, the trunk's
    // proximal joint: the reloaded model must say so too.
    const std::vector<Link>& links = c.options.model.links();
    const std::vector<Link>& reloaded = again.cases[0].options.model.links();
    ASSERT_EQ(reloaded.size(), links.size());
    int attached = 0;
    for (size_t i = 0; i < links.size(); ++i) {
      EXPECT_EQ(reloaded[i].attach_to_parent_proximal,
                links[i].attach_to_parent_proximal)
          << links[i].name;
      attached += links[i].attach_to_parent_proximal ? 1 : 0;
    }
    EXPECT_EQ(attached, 1);
  }
}

// A config file name that is not UTF-8 or holds a line break stays inside
// the resolved config's comment, which reloads (and the file is UTF-8).
TEST(ConfigLoaderTest, ResolvedConfigKeepsAStrangeFileNameInItsComment) {
  for (const std::string& name : {std::string("bad\xff"
                                              "name.yaml"),
                                  std::string("nl\ntask: 5.yaml")}) {
    const Study study = LoadStudyFromString("name: odd\n", name, {});
    const std::string yaml = CaseConfigYaml(study, study.cases[0]);
    EXPECT_EQ(yaml.find('\xff'), std::string::npos) << yaml;
    EXPECT_EQ(yaml.find("\ntask: 5"), std::string::npos) << yaml;
    EXPECT_NE(yaml.find(PrintableText(name)), std::string::npos) << yaml;
    const Study again = LoadStudyFromString(yaml, "resolved.yaml", {});
    EXPECT_EQ(CaseConfigJson(again.cases[0]), CaseConfigJson(study.cases[0]));
  }
  EXPECT_EQ(PrintableText("a\xff\n\tb\xc3\xa9"), "a\\xFF\\x0A\tb\xc3\xa9");
}

// "No time limit" is written as YAML's infinity, in the file and in --set,
// and a resolved config writes it back so.
TEST(ConfigLoaderTest, InfiniteMaxSecondsIsNoTimeLimit) {
  const Study file =
      LoadStudyFromString("solver:\n  max_seconds: .inf\n", "inf.yaml", {});
  const Study set =
      LoadStudyFromString("{}", "set.yaml", {"solver.max_seconds=.inf"});
  for (const Study* study : {&file, &set}) {
    const StudyCase& c = study->cases[0];
    EXPECT_TRUE(std::isinf(c.options.solver.max_seconds));
    EXPECT_GT(c.options.solver.max_seconds, 0.0);
    std::string error;
    EXPECT_TRUE(c.options.IsValid(&error)) << error;
    const std::string yaml = CaseConfigYaml(*study, c);
    EXPECT_NE(yaml.find("\n  max_seconds: .inf\n"), std::string::npos) << yaml;
    const Study again = LoadStudyFromString(yaml, "resolved.yaml", {});
    EXPECT_EQ(again.cases[0].options.solver.max_seconds,
              c.options.solver.max_seconds);
  }
}

TEST(ShardTest, ParsesKOverN) {
  Shard shard;
  std::string error;
  ASSERT_TRUE(ParseShard("2/8", &shard, &error));
  EXPECT_EQ(shard.index, 2);
  EXPECT_EQ(shard.count, 8);
  for (const char* bad :
       {"0/3", "4/3", "1/0", "a/b", "1-3", "1/", "/3", "-1/3", "1/3/4", ""}) {
    EXPECT_FALSE(ParseShard(bad, &shard, &error)) << bad;
    EXPECT_FALSE(error.empty());
  }
}

TEST(ShardTest, ReadsSlurmArrayVariables) {
  Shard shard;
  std::string error;
  unsetenv("SLURM_ARRAY_TASK_ID");
  unsetenv("SLURM_ARRAY_TASK_COUNT");
  unsetenv("SLURM_ARRAY_TASK_MIN");
  unsetenv("SLURM_ARRAY_TASK_STEP");
  EXPECT_FALSE(ShardFromEnvironment(&shard, &error));
  EXPECT_TRUE(error.empty());
  setenv("SLURM_ARRAY_TASK_ID", "0", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "4", 1);
  ASSERT_TRUE(ShardFromEnvironment(&shard, &error));
  EXPECT_EQ(shard.index, 1);
  EXPECT_EQ(shard.count, 4);
  setenv("SLURM_ARRAY_TASK_ID", "8", 1);
  setenv("SLURM_ARRAY_TASK_MIN", "2", 1);
  setenv("SLURM_ARRAY_TASK_STEP", "2", 1);
  ASSERT_TRUE(ShardFromEnvironment(&shard, &error));
  EXPECT_EQ(shard.index, 4);  // tasks 2, 4, 6, 8
  setenv("SLURM_ARRAY_TASK_ID", "10", 1);
  EXPECT_FALSE(ShardFromEnvironment(&shard, &error));
  EXPECT_FALSE(error.empty());
  unsetenv("SLURM_ARRAY_TASK_ID");
  unsetenv("SLURM_ARRAY_TASK_COUNT");
  unsetenv("SLURM_ARRAY_TASK_MIN");
  unsetenv("SLURM_ARRAY_TASK_STEP");
}

void ExpectPartition(const Study& study, int count) {
  std::vector<int> owner(study.cases.size(), 0);
  for (int k = 1; k <= count; ++k) {
    const std::vector<int> part = ShardCaseIndices(study, {k, count});
    for (size_t j = 1; j < part.size(); ++j) EXPECT_LT(part[j - 1], part[j]);
    for (int i : part) {
      ASSERT_GE(i, 0);
      ASSERT_LT(i, static_cast<int>(study.cases.size()));
      EXPECT_EQ(owner[i], 0) << "case " << i << " in two shards";
      owner[i] = k;
    }
  }
  for (size_t i = 0; i < owner.size(); ++i) {
    EXPECT_NE(owner[i], 0) << "case " << i << " in no shard";
    // A warm-start chain stays in one shard.
    const int source = study.cases[i].warm_start_source;
    if (source >= 0) {
      EXPECT_EQ(owner[source], owner[i]);
    }
  }
}

TEST(ShardTest, ShardsPartitionTheCases) {
  const std::string grid =
      "sweep:\n  grid:\n    task.period: [0.4, 0.5, 0.6]\n    "
      "contact.mu_static: [0.6, 0.7, 0.8, 0.9]\n";
  const Study plain = LoadStudyFromString(grid, "g.yaml", {});
  const Study chained =
      LoadStudyFromString("warm_start: true\n" + grid, "g.yaml", {});
  for (int count = 1; count <= 13; ++count) {
    ExpectPartition(plain, count);
    ExpectPartition(chained, count);
  }
  // Without warm starts, cases are dealt round-robin.
  EXPECT_EQ(ShardCaseIndices(plain, {2, 5}), (std::vector<int>{1, 6, 11}));
  // With them, each row of the grid (a chain along the last key) is dealt.
  EXPECT_EQ(ShardCaseIndices(chained, {2, 2}), (std::vector<int>{4, 5, 6, 7}));
  // A shard built in code is checked as --shard is: no division by zero.
  for (const Shard bad :
       {Shard{1, 0}, Shard{5, 2}, Shard{0, 2}, Shard{-1, 2}}) {
    std::string error;
    EXPECT_FALSE(bad.IsValid(&error));
    EXPECT_NE(error.find("need 1 <= K <= N"), std::string::npos) << error;
    EXPECT_THROW(ShardCaseIndices(plain, bad), std::invalid_argument);
  }
}

TEST(OptionKeysTest, DocsDescribeEveryKey) {
  std::ifstream in(SourceDir() + "/docs/config.md");
  ASSERT_TRUE(in) << "docs/config.md";
  const std::string docs((std::istreambuf_iterator<char>(in)),
                         std::istreambuf_iterator<char>());
  for (const OptionKey& key : OptionKeys()) {
    EXPECT_NE(docs.find("`" + key.path() + "`"), std::string::npos)
        << key.path() << " is not documented in docs/config.md";
  }
  for (const char* key :
       {"`name`", "`description`", "`warm_start`", "`sweep.grid`",
        "`sweep.zip`", "`cases`", "`output.dir`", "`model.preset`",
        "`model.links`", "`model.tip_link`", "`model.gravity`"}) {
    EXPECT_NE(docs.find(key), std::string::npos) << key;
  }
}

TEST(OptionKeysTest, DidYouMeanFindsCloseWords) {
  EXPECT_EQ(EditDistance("period", "perod"), 1);
  EXPECT_EQ(ClosestMatch("perod", {"period", "sl_guess"}), "period");
  EXPECT_EQ(ClosestMatch("zzzzzz", {"period", "sl_guess"}), "");
  // Two letters for two others is no likeness, however short the words.
  EXPECT_EQ(ClosestMatch("xx", {"rs", "rt"}), "");
  EXPECT_EQ(ClosestMatch("rx", {"rs", "tt"}), "rs");
}

}  // namespace
}  // namespace walkopt
