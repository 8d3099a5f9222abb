#!/usr/bin/env python3
"""Golden gravity torques for urdfcal's tests, computed independently with Pinocchio.

Run from the repository root (needs `pip install pin`, which brings numpy):

    python3 scripts/golden_gravity.py

Writes `crates/urdfcal/tests/data/golden_gravity.json`: for each case (URDF, chain
base -> tip, gravity vector, optional payload), samples of q (sample 0 is q = 0, then
uniform within the URDF limits, continuous joints [-pi, pi], numpy default_rng(SEED +
case index)) and `pinocchio.computeGeneralizedGravity` restricted to the chain's joints.

Model: `pinocchio.buildModelFromUrdf(path)` without a root joint (the URDF root link is
the universe; every case's base is the root link, so gravity is in the base frame).
Pinocchio models every movable joint of the tree; the chain's joints are mapped by name
(`getJointId`, `idx_qs`, `idx_vs`; a continuous joint has nq = 2: (cos q, sin q)), every
other joint stays at its neutral configuration 0. Links on fixed joints are merged into
their parent body by Pinocchio's URDF reader. `model.gravity.linear` is set to the case's
gravity. A payload (mass m at point c of the tip link frame) is added to the inertia of
the tip's parent joint as a point mass: `model.inertias[jid] += Inertia(m, X * c, 0)`,
X the tip BODY frame's placement in that joint.

Output: {"generator": ..., "cases": [{"urdf": path from the repo root, "base", "tip",
"joints": [chain movable joints], "gravity": [gx, gy, gz], "payload": null or
{"mass": m, "point": [x, y, z]}, "samples": [{"q": [...], "tau": [...]}]}]}
(tau in N m, N for prismatic joints, in "joints" order; floats by repr).
"""

import json
import math
import sys

import numpy as np
import pinocchio as pin

SEED = 20261221
N_RANDOM = 20

BAXTER = "crates/urdfcal/robots/baxter.urdf"
GRAVITY_ROBOT = "crates/urdfcal/tests/data/gravity_robot.urdf"
OUT = "crates/urdfcal/tests/data/golden_gravity.json"
G0 = [0.0, 0.0, -9.81]
CASES = [
    (BAXTER, "base", "left_hand_link", G0, None),
    (BAXTER, "base", "left_gripper", G0, None),
    (BAXTER, "base", "right_hand_link", [0.7, -1.3, -9.6], {"mass": 1.5, "point": [0.01, -0.02, 0.15]}),
    (GRAVITY_ROBOT, "world", "tool_link", G0, None),
    (GRAVITY_ROBOT, "world", "tool_link", [-2.0, 3.0, -8.5], {"mass": 0.9, "point": [0.03, 0.05, 0.12]}),
    (GRAVITY_ROBOT, "world", "link4a", G0, None),
]


def chain_joints(model, base, tip):
    """Pinocchio joint ids of the movable joints on the path base -> tip, base first."""
    fid = model.getFrameId(tip, pin.FrameType.BODY)
    if fid >= model.nframes:
        raise SystemExit("Pinocchio has no BODY frame %s" % tip)
    jid = model.frames[fid].parentJoint
    ids = []
    while jid != 0:
        ids.append(jid)
        jid = model.parents[jid]
    if base != model.frames[model.getFrameId(base)].name or model.frames[model.getFrameId(base)].parentJoint != 0:
        raise SystemExit("base %s is not a link on the universe joint" % base)
    return ids[::-1], fid


def config(model, ids, q):
    c = pin.neutral(model)
    for jid, v in zip(ids, q):
        iq, nq = model.idx_qs[jid], model.nqs[jid]
        if nq == 1:
            c[iq] = v
        elif nq == 2:
            c[iq], c[iq + 1] = math.cos(v), math.sin(v)
        else:
            raise SystemExit("joint %s: nq = %d" % (model.names[jid], nq))
    return c


def limits(model, ids):
    lo, hi = [], []
    for jid in ids:
        iq = model.idx_qs[jid]
        if model.nqs[jid] == 2:
            lo.append(-math.pi)
            hi.append(math.pi)
        else:
            lo.append(model.lowerPositionLimit[iq])
            hi.append(model.upperPositionLimit[iq])
    return np.array(lo), np.array(hi)


def case(index, path, base, tip, gravity, payload, report):
    model = pin.buildModelFromUrdf(path)
    ids, fid = chain_joints(model, base, tip)
    if payload is not None:
        frame = model.frames[fid]
        com = frame.placement.act(np.array(payload["point"]))
        model.inertias[frame.parentJoint] += pin.Inertia(payload["mass"], com, np.zeros((3, 3)))
    model.gravity.linear = np.array(gravity)
    data = model.createData()
    lo, hi = limits(model, ids)
    rng = np.random.default_rng(SEED + index)
    qs = [np.zeros(len(ids))] + [rng.uniform(lo, hi) for _ in range(N_RANDOM)]
    samples = []
    for q in qs:
        g = pin.computeGeneralizedGravity(model, data, config(model, ids, q))
        tau = [float(g[model.idx_vs[jid]]) for jid in ids]
        samples.append({"q": [float(v) for v in q], "tau": tau})
    report.append(
        "%s %s -> %s: %d joints, %d samples, max |tau| = %.4g"
        % (path, base, tip, len(ids), len(samples), max(abs(t) for s in samples for t in s["tau"]))
    )
    return {
        "urdf": path,
        "base": base,
        "tip": tip,
        "joints": [model.names[j] for j in ids],
        "gravity": gravity,
        "payload": payload,
        "samples": samples,
    }


def main():
    report = []
    doc = {
        "generator": "scripts/golden_gravity.py: Pinocchio (pin) %s, numpy %s; buildModelFromUrdf "
        "without root joint, computeGeneralizedGravity; sample 0 is q = 0, then %d samples "
        "uniform within limits (continuous: [-pi, pi]), numpy default_rng(%d + case index)"
        % (pin.__version__, np.__version__, N_RANDOM, SEED),
        "cases": [case(i, *c, report) for i, c in enumerate(CASES)],
    }
    lines = ['{\n  "generator": %s,\n  "cases": [\n' % json.dumps(doc["generator"])]
    for ci, c in enumerate(doc["cases"]):
        head = {k: v for k, v in c.items() if k != "samples"}
        lines.append("    %s,\n" % json.dumps(head)[:-1])
        lines.append('     "samples": [\n')
        for si, s in enumerate(c["samples"]):
            lines.append("      %s%s\n" % (json.dumps(s), "," if si + 1 < len(c["samples"]) else ""))
        lines.append("    ]}%s\n" % ("," if ci + 1 < len(doc["cases"]) else ""))
    lines.append("  ]\n}\n")
    text = "".join(lines)
    if json.loads(text) != doc:
        raise SystemExit("JSON round trip failed")
    with open(OUT, "w", encoding="utf-8", newline="\n") as f:
        f.write(text)
    report.append("wrote %s" % OUT)
    print("\n".join(report))
    return 0


if __name__ == "__main__":
    sys.exit(main())
