#!/usr/bin/env python3
"""Writes tests/data/report_fixture/: a small results folder for report_test.

Run once from the repository root:  python3 tests/data/make_report_fixture.py

The folder has the layout and file formats of `walkopt run` (docs/results.md)
for two cases of the Table 1 study (A: T = 0.4 s, B: T = 0.5 s) of the seed
biped with RABBIT's legs (src/planar_model.cc). It is NOT a solver output:
the motion is a hand-made gait (hip moving forward at constant speed, the
swing foot on a minimum-jerk arc landing at 13.5/18 of the step, each leg by
two-link inverse kinematics), but every derived column is computed from it
with the real kinematics and point-mass inverse dynamics, so the numbers are
physically consistent: tau from tau = sum_i J_i^T m_i (a_i + g) - J_tip^T
lambda, lambda carrying a smoothly growing share of the body's weight after
touch-down, t_c the first node with lambda_y > 0.1 N, f0 and COT by the
trapezoidal rule on the nodes. The iteration histories are made up (three
continuation stages converging geometrically); as in a real solve, each
solve's history runs from iteration 0 to its iteration count. Case B did not
converge: its last stage ran into the iteration limit and was restarted
twice, each restart failing too. Numbers carry 6 significant digits to keep
the fixture small.
"""
import json
import math
import os

G = 9.81
# name, parent, length, mass, mass_position, joint_min, joint_max, mirror
PI = math.pi
DEG = PI / 180
LINKS = [
    ("right_shank", "root", 0.4, 3.2, 0.4 - 0.128, 0.0, PI, "left_shank"),
    ("right_thigh", "right_shank", 0.4, 6.8, 0.4 - 0.163, 0.0, 135 * DEG,
     "left_thigh"),
    ("left_thigh", "right_thigh", 0.4, 6.8, 0.163, -PI - 150 * DEG,
     -PI + 150 * DEG, "right_thigh"),
    ("left_shank", "left_thigh", 0.4, 3.2, 0.128, -135 * DEG, 0.0,
     "right_shank"),
]
MASS = sum(link[3] for link in LINKS)
NUM_NODES = 19
NUM_SAMPLES = 41
HIP_HEIGHT = 0.72
STEP_HEIGHT = 0.06


def fmt(value):
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "nan"
    if value == 0:
        return "0"
    if float(value).is_integer() and abs(value) < 1e15:
        return "%d" % value
    return "%.6g" % value


def min_jerk(s):
    s = min(max(s, 0.0), 1.0)
    return s * s * s * (10 - 15 * s + 6 * s * s)


def smoothstep(s):
    s = min(max(s, 0.0), 1.0)
    return s * s * (3 - 2 * s)


def two_link(origin, target, l1, l2, sign):
    dx, dy = target[0] - origin[0], target[1] - origin[1]
    d = math.hypot(dx, dy)
    alpha = math.atan2(dy, dx)
    beta = math.acos(max(-1.0, min(1.0, (l1 * l1 + d * d - l2 * l2) /
                                   (2 * l1 * d))))
    a1 = alpha + sign * beta
    knee = (origin[0] + l1 * math.cos(a1), origin[1] + l1 * math.sin(a1))
    a2 = math.atan2(target[1] - knee[1], target[0] - knee[0])
    return a1, a2


def gait_q(t, period, sl, land):
    s = t / period
    hip = (-sl / 2 + sl * s, HIP_HEIGHT + 0.012 * math.sin(PI * s))
    if s < land:
        # Zero velocity at lift-off and touch-down, zero vertical acceleration.
        u = max(s / land, 0.0)
        foot = (-sl + sl * (1 - math.cos(PI * u)), STEP_HEIGHT * 64 * (u * (1 - u)) ** 3)
    else:
        foot = (sl, 0.0)
    # Stance knee forward of the ankle-hip line (clockwise from it), swing
    # knee forward of the hip-foot line (counter-clockwise).
    phi0, phi1 = two_link((0.0, 0.0), hip, 0.4, 0.4, -1)
    phi2, phi3 = two_link(hip, foot, 0.4, 0.4, +1)
    hip_angle = phi2 - phi1
    while hip_angle > 0:
        hip_angle -= 2 * PI
    while hip_angle <= -2 * PI:
        hip_angle += 2 * PI
    return [0.0, 0.0, 0.0, phi0, phi1 - phi0, hip_angle, phi3 - phi2]


def points(q):
    """Joint points P0..P4 and the point masses, from q."""
    joints = [(q[0], q[1])]
    masses = []
    phi = q[2]
    for i, link in enumerate(LINKS):
        phi += q[3 + i]
        start = joints[-1]
        e = (math.cos(phi), math.sin(phi))
        joints.append((start[0] + link[2] * e[0], start[1] + link[2] * e[1]))
        masses.append((start[0] + link[4] * e[0], start[1] + link[4] * e[1]))
    return joints, masses


def jacobian(point, link_index, joints):
    """d point / d q for a point on link `link_index`: columns x0, y0, rot0,
    then the joints at P0, P1, ... that move the link."""
    columns = [(1.0, 0.0), (0.0, 1.0)]
    for j in range(len(LINKS) + 1):  # rot0 and the 4 revolute joints
        origin = joints[max(0, j - 1)]
        if j - 1 <= link_index:
            columns.append((-(point[1] - origin[1]), point[0] - origin[0]))
        else:
            columns.append((0.0, 0.0))
    return columns


def derivative(f, t, h):
    a, b = f(t - h), f(t + h)
    return [(y - x) / (2 * h) for x, y in zip(a, b)]


def second_derivative(f, t, h):
    a, b, c = f(t - h), f(t), f(t + h)
    return [(x - 2 * y + z) / (h * h) for x, y, z in zip(a, b, c)]


def flat(q):
    joints, masses = points(q)
    com = [sum(link[3] * m[k] for link, m in zip(LINKS, masses)) / MASS
           for k in range(2)]
    return [c for m in masses for c in m] + list(joints[-1]) + com


def sample(t, period, sl, land):
    q_of = lambda time: gait_q(time, period, sl, land)
    h = 1e-4 * period
    q = q_of(t)
    qd = derivative(q_of, t, h)
    qdd = second_derivative(q_of, t, h)
    joints, masses = points(q)
    geometry = lambda time: flat(q_of(time))
    acc = second_derivative(geometry, t, h)
    vel = derivative(geometry, t, h)
    # Share of the weight on the swing foot after touch-down.
    share = smoothstep((t / period - land) / (1 - land))
    com_acc = acc[10:12]
    lam = (share * MASS * com_acc[0], share * MASS * (com_acc[1] + G))
    tau = [0.0] * 7
    for i, (link, m) in enumerate(zip(LINKS, masses)):
        force = (link[3] * acc[2 * i], link[3] * (acc[2 * i + 1] + G))
        for k, col in enumerate(jacobian(m, i, joints)):
            tau[k] += col[0] * force[0] + col[1] * force[1]
    for k, col in enumerate(jacobian(joints[-1], len(LINKS) - 1, joints)):
        tau[k] -= col[0] * lam[0] + col[1] * lam[1]
    return {
        "t": t, "q": q, "qd": qd, "qdd": qdd, "tau": tau,
        "lambda": lam, "foot": joints[-1], "foot_d": vel[8:10],
        "clearance": 0.0, "com": flat(q)[10:12],
    }


def columns():
    names = ["x0", "y0", "rot0"] + [link[0] for link in LINKS]
    out = ["t"]
    for prefix in ("q_", "qd_", "qdd_", "tau_"):
        out += [prefix + n for n in names]
    return out + ["lambda_x", "lambda_y", "foot_x", "foot_y", "foot_xd",
                  "foot_yd", "clearance", "com_x", "com_y"]


def csv(samples):
    lines = [",".join(columns())]
    for s in samples:
        values = ([s["t"]] + s["q"] + s["qd"] + s["qdd"] + s["tau"] +
                  list(s["lambda"]) + list(s["foot"]) + list(s["foot_d"]) +
                  [s["clearance"]] + list(s["com"]))
        lines.append(",".join(fmt(v) for v in values))
    return "\n".join(lines) + "\n"


def trapezoid(values, ts):
    return sum((values[i] + values[i + 1]) / 2 * (ts[i + 1] - ts[i])
               for i in range(len(ts) - 1))


def history(stage, count, objective):
    rows = []
    for k in range(count + 1):
        decay = 0.35 ** k
        rows.append({
            "iteration": k,
            "objective": round_sig(objective * (1 + 0.8 * decay / (stage + 1))),
            "primal_infeasibility": round_sig(3e-1 * decay / 10 ** stage),
            "dual_infeasibility": round_sig(2e0 * 0.45 ** k / 10 ** stage),
            "complementarity": 0,
            "step_norm": round_sig(0.5 * decay),
            "step_length": 1 if k else 0,
            "regularization": 0,
            "penalty": 10,
            "line_search_trials": 1 if k else 0,
            "factorizations": 1,
            "note": "",
        })
    return rows


def round_sig(x):
    return float("%.6g" % x)


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def make_case(root, case_id, period, sl_guess, sl, land, status, solves):
    """solves: (stage index, restart, iterations) of each solve, in order."""
    converged = status in ("converged", "acceptable")
    nodes = [sample(period * k / (NUM_NODES - 1), period, sl, land)
             for k in range(NUM_NODES)]
    fine = [sample(period * k / (NUM_SAMPLES - 1), period, sl, land)
            for k in range(NUM_SAMPLES)]
    ts = [s["t"] for s in nodes]
    f0 = trapezoid([sum(x * x for x in s["tau"][3:]) for s in nodes], ts) / (
        MASS ** 2 * G ** 1.5 * sl ** 2.5)
    cot = trapezoid([sum(abs(a * b) for a, b in zip(s["tau"][3:], s["qd"][3:]))
                     for s in nodes], ts) / (MASS * G * sl)
    tc = next((s["t"] for s in nodes if s["lambda"][1] > 0.1), float("nan"))
    row = {
        "case": case_id, "period": period, "sl_guess": sl_guess,
        "sl_lower": round_sig(0.5 * period), "sl": sl,
        "speed": round_sig(sl / period), "tc": round_sig(tc),
        "tc_percent": round_sig(100 * tc / period), "f0": round_sig(f0),
        "cot": round_sig(cot), "status": status,
        "iterations": sum(count for _, _, count in solves),
        "solve_seconds": 1.5, "max_violation": 4.2e-9,
        "converged": converged,
        "swept": {"task.period": period, "task.sl_guess": sl_guess},
    }
    stages = []
    sharp = [(1e3, 20), (1e4, 44.7214), (1e5, 100)]
    for n, (k, restart, count) in enumerate(solves):
        last = n == len(solves) - 1
        stages.append({
            "contact_sharpness": sharp[k][0], "sliding_sharpness": sharp[k][1],
            "complementarity_penalty": 1000, "restart": restart,
            "num_nodes": NUM_NODES, "num_control_points": 9,
            "summary": {
                "backend": "sqp", "termination_type": status if last or k == 2
                else "converged", "message": "fixture",
                "objective": row["f0"],
                "max_constraint_violation": 4.2e-9, "stationarity": 1e-9,
                "complementarity": 0, "unscaled_stationarity": 1e-9,
                "unscaled_complementarity": 0, "num_iterations": count,
                "num_objective_evaluations": count + 1,
                "num_gradient_evaluations": count + 1,
                "num_constraint_evaluations": count + 1,
                "num_jacobian_evaluations": count + 1,
                "num_hessian_evaluations": count,
                "num_factorizations": count, "evaluation_seconds": 0.3,
                "linear_solver_seconds": 0.1, "other_seconds": 0.1,
                "total_seconds": 0.5, "x": [], "constraint_multipliers": [],
                "bound_multipliers": [],
                "iterations": history(k, count, row["f0"]),
            }})
    links = [{"name": n, "parent": p, "length": l, "mass": m,
              "mass_position": round_sig(mp), "inertia": 0,
              "joint_min": round_sig(lo), "joint_max": round_sig(hi),
              "mirror": mi, "mirror_reversed": True}
             for n, p, l, m, mp, lo, hi, mi in LINKS]
    config = {
        "model": {"name": "seed_biped", "gravity": G, "tip_link": "left_shank",
                  "total_mass": MASS, "links": links},
        "task": {"period": period, "sl_guess": sl_guess, "min_speed": 0.5,
                 "num_nodes": NUM_NODES, "num_control_points": 9,
                 "clearance_height": 0, "joint_limits": True},
        "contact": {"mu_static": 0.8, "mu_dynamic": 0.6,
                    "contact_sharpness": 1e5, "sliding_sharpness": 100,
                    "contact_threshold": 0.1},
        "continuation": {"stages": 3, "contact_sharpness_start": 1e3,
                         "sliding_sharpness_start": 20},
        "solver": {"backend": "sqp", "hessian": "exact", "tolerance": 1e-8,
                   "constraint_tolerance": 1e-8, "acceptable_tolerance": 1e-6,
                   "max_iterations": 3000, "max_seconds": 3600,
                   "verbose": False},
        "output": {"trajectory_samples": NUM_SAMPLES},
    }
    solution = {
        "case": case_id, "study": "table1", "fingerprint": "0123456789abcdef",
        "warm_start_from": None, "summary": row, "termination_type": status,
        "message": "fixture: hand-made gait, not a solver result",
        "converged": converged, "total_mass": MASS, "sl": sl,
        "sl_lower": row["sl_lower"], "speed": row["speed"],
        "contact_time": row["tc"], "contact_time_percent": row["tc_percent"],
        "f0": row["f0"], "cot": row["cot"], "max_violation": 4.2e-9,
        "violations": {"dynamics": 1e-10, "friction_cone": 0,
                       "sliding": 4.2e-9, "clearance": 0},
        "solve_seconds": 1.5, "stages": stages, "x": [],
        "num_nodes": NUM_NODES, "nodes": "nodes.csv",
        "num_trajectory_samples": NUM_SAMPLES,
        "trajectory": "trajectory.csv", "config": config,
    }
    d = os.path.join(root, "cases", case_id)
    write(os.path.join(d, "trajectory.csv"), csv(fine))
    write(os.path.join(d, "nodes.csv"), csv(nodes))
    write(os.path.join(d, "solver.log"), "fixture: no solver ran\n")
    write(os.path.join(d, "config.yaml"),
          "# fixture case %s: the keys that set it apart\nname: table1\n"
          "task:\n  period: %s\n  sl_guess: %s\n  min_speed: 0.5\n"
          "cases:\n  - id: %s\n" % (case_id, fmt(period), fmt(sl_guess),
                                    case_id))
    write(os.path.join(d, "solution.json"), json.dumps(solution, indent=1) +
          "\n")
    return row


def main():
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                        "report_fixture")
    rows = [make_case(root, "A", 0.4, 0.3, 0.3, 15.5 / 18, "converged",
                      [(0, 0, 9), (1, 0, 5), (2, 0, 4)]),
            make_case(root, "B", 0.5, 0.4, 0.35, 14.5 / 18, "iteration_limit",
                      [(0, 0, 11), (1, 0, 6), (2, 0, 2), (2, 1, 2),
                       (2, 2, 3)])]
    write(os.path.join(root, "study.json"), json.dumps({
        "study": "table1", "source": "configs/table1.yaml",
        "fingerprint": "fedcba9876543210", "shard": {"index": 1, "count": 1},
        "cases": ["A", "B"], "shard_cases": ["A", "B"]}, indent=2) + "\n")
    write(os.path.join(root, "summary.json"), json.dumps({
        "study": "table1", "num_cases": 2,
        "num_converged": sum(r["converged"] for r in rows),
        "cases": rows}, indent=2) + "\n")
    keys = ["case", "period", "sl_guess", "sl_lower", "sl", "speed", "tc",
            "tc_percent", "f0", "cot", "status", "iterations",
            "solve_seconds", "max_violation"]
    write(os.path.join(root, "summary.csv"), ",".join(keys) + "\n" + "".join(
        ",".join(r[k] if isinstance(r[k], str) else fmt(r[k]) for k in keys) +
        "\n" for r in rows))
    for r in rows:
        print(r["case"], "sl", r["sl"], "tc%", r["tc_percent"], "f0", r["f0"],
              "cot", r["cot"])


if __name__ == "__main__":
    main()
