#!/usr/bin/env python3
"""Simulate, calibrate, plot, write the corrected URDF: urdfcal in a notebook's steps.

    pip install ./crates/urdfcal-py       # from the repository root; matplotlib optional
    python crates/urdfcal-py/examples/calibrate.py [OUT_DIR]

Writes OUT_DIR/calibrated.urdf, OUT_DIR/report.json and, when matplotlib is installed,
OUT_DIR/errors.png (OUT_DIR defaults to ./urdfcal-example).
"""

import json
import pathlib
import sys

import numpy as np

import urdfcal

out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "urdfcal-example")
out.mkdir(parents=True, exist_ok=True)

# %% 1. A robot whose real geometry differs from its URDF: Baxter's left arm with random
# errors of 2 mm in the joint origins and the tool point and 5 mrad in the orientations,
# measured by a tracker with 0.5 mm noise per axis.
robot = urdfcal.Robot.baxter()
sim = urdfcal.simulate(scenario="random", robot=robot, tool=(0.0, 0.0, 0.1),
                       n_identify=120, n_validate=80, noise=0.5e-3, seed=1)
chain = sim["chain"]
ident, val = sim["identify"], sim["validate"]
print(chain)
print("joints:", ", ".join(chain.joint_names))

# %% 2. Calibrate (Levenberg-Marquardt over positions, orientations and the tool point)
# and look at the parameters that moved most.
cal = urdfcal.calibrate(chain, ident["q"], ident["x"], sigma=0.5e-3,
                        validate=(val["q"], val["x"]))
print(cal)
nominal = dict(zip(chain.parameter_names, chain.nominal_parameters))
moved = sorted(cal.estimated, key=lambda n: -abs(cal.parameters[n][0] - nominal[n]))
for name in moved[:8]:
    est, se = cal.parameters[name]
    unit = "mm" if ".origin." in name or name.startswith("tool") else "mrad"
    spread = f"  (± {se * 1e3:.3f})" if se is not None else ""
    print(f"  {name:24s} change {(est - nominal[name]) * 1e3:+8.3f} {unit}{spread}")

# %% 3. Accuracy on the held-out poses, before and after.
before = np.linalg.norm(chain.fk(val["q"]) - val["x"], axis=1)
after = cal.errors(val["q"], val["x"])
print(f"validation error [mm]: before mean {before.mean() * 1e3:.3f} max {before.max() * 1e3:.3f};"
      f" after mean {after.mean() * 1e3:.3f} max {after.max() * 1e3:.3f}")
print("verdict:", "usable" if cal.usable else "NOT usable", "-",
      cal.report["usability"]["reasons"] or "no objection")

# %% 4. Plot (if matplotlib is installed).
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib not installed: no plot (pip install matplotlib)")
else:
    fig, ax = plt.subplots(figsize=(6, 3.5))
    bins = np.linspace(0, before.max() * 1e3, 30)
    ax.hist(before * 1e3, bins=bins, alpha=0.6, label="nominal URDF")
    ax.hist(after * 1e3, bins=bins, alpha=0.6, label="calibrated")
    ax.set_xlabel("position error on validation poses [mm]")
    ax.set_ylabel("poses")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "errors.png", dpi=120)
    print("wrote", out / "errors.png")

# %% 5. The corrected URDF (only the changed origins differ from the input) and the report.
cal.write_urdf(out / "calibrated.urdf")
(out / "report.json").write_text(cal.report_json)
print("wrote", out / "calibrated.urdf", "and", out / "report.json")
print("corrected joint origins:", ", ".join(json.loads(cal.report_json)["origins"]))
