#!/usr/bin/env python3
"""Forward kinematics of 10,000 poses: urdfcal from Python vs Pinocchio's Python bindings
(and, with --rust, the Rust batch figure of the criterion benchmark, run right after).

    python crates/urdfcal-py/bench/fk_benchmark.py [--rust] [--repeats 30]

Chain: the embedded Baxter's base -> left_hand_link (7 joints), tool point 0; poses
uniform within the joint limits, numpy.random.default_rng(20261222). urdfcal: one
`chain.fk(q)` call on the (10000, 7) array. Pinocchio (`pip install pin`): the usual
per-pose loop `forwardKinematics` + `updateFramePlacement` (its Python API has no batch
call), on the same URDF without a root joint; both results are checked to agree to
1e-12. Times: the median and the best of `--repeats` runs (time.perf_counter).
"""

import argparse
import pathlib
import re
import statistics
import subprocess
import time

import numpy as np

import urdfcal

REPO = pathlib.Path(__file__).resolve().parents[3]
BAXTER = REPO / "crates" / "urdfcal" / "robots" / "baxter.urdf"
N = 10_000


def timed(f, repeats):
    f()  # warm-up
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return statistics.median(times), min(times)


def poses(chain):
    rng = np.random.default_rng(20261222)
    lim = np.array([j["limits"] for j in chain.info()["joints"]])
    return rng.uniform(lim[:, 0], lim[:, 1], (N, chain.dof))


def pinocchio_fk(chain, q, repeats):
    try:
        import pinocchio as pin
    except ImportError:
        return None
    model = pin.buildModelFromUrdf(str(BAXTER))
    data = model.createData()
    frame = model.getFrameId(chain.tip, pin.BODY)
    idx = [model.idx_qs[model.getJointId(n)] for n in chain.joint_names]
    qfull = pin.neutral(model)
    rows = np.empty((N, 3))

    def run():
        for i in range(N):
            qfull[idx] = q[i]
            pin.forwardKinematics(model, data, qfull)
            rows[i] = pin.updateFramePlacement(model, data, frame).translation

    med, best = timed(run, max(3, repeats // 5))
    return med, best, rows, pin.__version__


def rust_batch():
    """The criterion median of fk_batch/tool_positions_10000 (cargo bench)."""
    cmd = ["cargo", "bench", "-p", "urdfcal", "--bench", "kinematics", "--", "fk_batch",
           "--warm-up-time", "1", "--measurement-time", "3"]
    out = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, check=True).stdout
    m = re.search(r"tool_positions_10000\s+time:\s+\[\S+ \S+ (\S+) (\S+) \S+ \S+\]", out)
    value, unit = float(m.group(1)), m.group(2)
    return value * {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}[unit]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=30)
    ap.add_argument("--rust", action="store_true", help="also run the Rust criterion benchmark")
    a = ap.parse_args()
    chain = urdfcal.Robot.baxter().chain()
    q = poses(chain)
    qf = np.asfortranarray(q)
    med, best = timed(lambda: chain.fk(q), a.repeats)
    fmed, fbest = timed(lambda: chain.fk(qf), a.repeats)
    print(f"urdfcal chain.fk, {N} poses, C array:       median {med * 1e3:.3f} ms, best {best * 1e3:.3f} ms"
          f" ({best / N * 1e9:.0f} ns/pose)")
    print(f"urdfcal chain.fk, {N} poses, Fortran array: median {fmed * 1e3:.3f} ms, best {fbest * 1e3:.3f} ms")
    fr_med, fr_best = timed(lambda: chain.fk_frames(q), a.repeats)
    print(f"urdfcal chain.fk_frames, {N} poses:         median {fr_med * 1e3:.3f} ms, best {fr_best * 1e3:.3f} ms")
    pin_result = pinocchio_fk(chain, q, a.repeats)
    if pin_result is None:
        print("pinocchio: not installed (pip install pin)")
    else:
        pmed, pbest, rows, version = pin_result
        diff = np.abs(rows - chain.fk(q)).max()
        assert diff < 1e-12, diff
        print(f"pinocchio {version} per-pose loop, {N} poses: median {pmed * 1e3:.1f} ms, best {pbest * 1e3:.1f} ms"
              f" (urdfcal {pmed / med:.0f}x faster by the medians; results agree to {diff:.1e} m)")
    if a.rust:
        r = rust_batch()
        print(f"rust fk_batch/tool_positions_10000 (criterion median): {r * 1e3:.3f} ms;"
              f" python/rust = {med / r:.2f} (medians), {best / r:.2f} (best)")


if __name__ == "__main__":
    main()
