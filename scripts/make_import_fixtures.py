#!/usr/bin/env python3
"""Recordings of a small measurement campaign for the tests of `urdfcal import`.

Run from the repository root (needs `pip install mcap mcap-ros2-support numpy`):

    python3 scripts/make_import_fixtures.py

Writes, in `crates/urdfcal/tests/data/import/`:

* `bag/` - a ROS 2 bag folder (`metadata.yaml`, `bag_0.mcap`, zstd chunks): the topic
  `/robot/joint_states` (CDR `sensor_msgs/msg/JointState`, 10 Hz, the names in a
  shuffled order in every message, with joints outside the chain: head_pan, right_s0,
  a gripper finger), a second publisher on the same topic that sends only the gripper's
  two fingers (every second), and `/tracker/status` (`std_msgs/msg/String`, 1 Hz);
* `joint_states.csv` - the first 11.3 s of the same joint states as
  `rostopic echo -p /robot/joint_states` writes them (ROS 1: `%time`,
  `field.header.stamp` in nanoseconds, names, positions, velocities, efforts), without
  the gripper-only messages;
* `tracker.csv` - the tool point (the origin of left_hand_link) at 10 Hz on the joint
  states' clock, `time,x,y,z` in metres, with N(0, 0.05 mm) noise per axis (seeded);
* `tracker_mm.csv` - the same samples without noise, on the tracker's own clock
  (joint-state time = tracker time + 1766361590 s), header `Time [s],X [mm],Y [mm],Z [mm]`;
* `expected.csv` - the schedule: per stationary window, its first and last joint-state
  time, the number of tracker samples inside, the joint values and the true tool point
  (forward kinematics of the embedded Baxter URDF computed here with numpy:
  `Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll)` then the rotation about the joint axis).

The schedule (JS clock, t0 = 1766361600 s, samples every 0.1 s on integer nanoseconds):
24 poses drawn uniformly inside the URDF limits less 20 % of each range (rounded to
1e-4 rad). Pose 0 is held 2.0 s; every later pose is reached by a 1.0 s cosine move
(zero speed at both ends) and held 1.5 s. Between poses 7 and 8 the arm stops 0.6 s at
the midpoint (too short for a window). The tracker is blocked during the dwell of pose
5 (no samples: that window has none). The tracker runs from 0.463 s before the first joint
state to 0.537 s after the last, at t0 + 0.037 s + k * 0.1 s.

Windows by the rules of `urdfcal import` (dwell 1 s, 0.01 rad/s, speed span 0.1 s):
a dwell held from tick a (the end of the move) to tick b (the start of the next) gives
the window of samples a .. b-1 (sample b's speed is measured into the next move).
"""

import math
import os
import random
import xml.etree.ElementTree as ET

import numpy as np
from mcap_ros2.writer import Writer

SEED = 20261222
URDF = "crates/urdfcal/robots/baxter.urdf"
OUT = "crates/urdfcal/tests/data/import"
BASE, TIP = "base", "left_hand_link"
T0 = 1766361600  # seconds, the joint states' clock
TRACKER_CLOCK = 1766361590  # joint-state time = tracker time + this
TICK_NS = 100_000_000
N_POSES = 24
NOISE = 5e-5
CSV_TICKS = 114  # rows of joint_states.csv: ticks 0..113
OTHERS = {"head_pan": 0.1, "right_s0": -0.3, "l_gripper_l_finger_joint": 0.02}
GRIPPER = ["l_gripper_l_finger_joint", "l_gripper_r_finger_joint"]

JOINT_STATE_MSG = """std_msgs/Header header
string[] name
float64[] position
float64[] velocity
float64[] effort
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
"""


def floats(text, default):
    return [float(v) for v in text.split()] if text is not None else list(default)


def chain(path):
    """The movable joints from BASE to TIP: (name, xyz, rpy, axis, lower, upper) and the
    fixed joints' transforms folded in as (None, xyz, rpy, ...)."""
    root = ET.parse(path).getroot()
    by_child = {}
    for el in root.findall("joint"):
        o = el.find("origin")
        a = el.find("axis")
        lim = el.find("limit")
        by_child[el.find("child").attrib["link"]] = dict(
            name=el.attrib["name"],
            kind=el.attrib["type"],
            parent=el.find("parent").attrib["link"],
            xyz=floats(o.attrib.get("xyz") if o is not None else None, [0, 0, 0]),
            rpy=floats(o.attrib.get("rpy") if o is not None else None, [0, 0, 0]),
            axis=floats(a.attrib.get("xyz") if a is not None else None, [1, 0, 0]),
            lower=float(lim.attrib["lower"]) if lim is not None else -math.pi,
            upper=float(lim.attrib["upper"]) if lim is not None else math.pi,
        )
    joints = []
    link = TIP
    while link != BASE:
        j = by_child[link]
        joints.append(j)
        link = j["parent"]
    return joints[::-1]


def rot_rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y))
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def rot_axis(axis, q):
    k = np.array(axis) / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(q) * kx + (1 - math.cos(q)) * kx @ kx


def fk(joints, q):
    """The origin of TIP in BASE for the movable joint values q."""
    R = np.eye(3)
    p = np.zeros(3)
    i = 0
    for j in joints:
        p = p + R @ np.array(j["xyz"])
        R = R @ rot_rpy(*j["rpy"])
        if j["kind"] in ("revolute", "continuous"):
            R = R @ rot_axis(j["axis"], q[i])
            i += 1
    return p


def main():
    rng = random.Random(SEED)
    nrng = np.random.default_rng(SEED)
    joints = chain(URDF)
    movable = [j for j in joints if j["kind"] in ("revolute", "continuous")]
    names = [j["name"] for j in movable]
    poses = []
    for _ in range(N_POSES):
        q = []
        for j in movable:
            m = 0.2 * (j["upper"] - j["lower"])
            q.append(round(rng.uniform(j["lower"] + m, j["upper"] - m), 4))
        poses.append(q)

    # Segments in ticks: ("hold", q, n) or ("move", q_from, q_to, n).
    segs = [("hold", poses[0], 20, 0)]
    for i in range(1, N_POSES):
        if i == 8:
            mid = [(a + b) / 2 for a, b in zip(poses[7], poses[8])]
            segs += [("move", poses[7], mid, 5), ("hold", mid, 6, None), ("move", mid, poses[8], 5)]
        else:
            segs.append(("move", poses[i - 1], poses[i], 10))
        segs.append(("hold", poses[i], 15, i))

    def state(tick_f):
        """q and dq/dt at a (fractional) tick."""
        t = 0.0
        for s in segs:
            n = s[2] if s[0] == "hold" else s[3]
            if tick_f < t + n or s is segs[-1]:
                u = tick_f - t
                if s[0] == "hold":
                    return list(s[1]), [0.0] * len(names)
                a, b = np.array(s[1]), np.array(s[2])
                x = min(max(u / n, 0.0), 1.0)
                q = a + (b - a) * (1 - math.cos(math.pi * x)) / 2
                dq = (b - a) * math.pi / 2 * math.sin(math.pi * x) / (n * 0.1)
                return list(q), list(dq)
            t += n
        raise AssertionError

    total = sum(s[2] if s[0] == "hold" else s[3] for s in segs)
    # Windows: (pose, first tick, last tick).
    windows = []
    t = 0
    for s in segs:
        n = s[2] if s[0] == "hold" else s[3]
        if s[0] == "hold" and s[3] is not None:
            windows.append((s[3], t, t + n - 1))
        t += n
    # The last hold has no next move: its last sample has no span ahead.
    windows[-1] = (windows[-1][0], windows[-1][1], total - 1)
    # Ticks 0..total inclusive carry messages; the last hold runs to tick `total`.
    n_ticks = total + 1
    blocked = next((a, b) for p, a, b in windows if p == 5)

    os.makedirs(f"{OUT}/bag", exist_ok=True)
    msgs = []
    for k in range(n_ticks):
        q, dq = state(k)
        entries = list(zip(names, q, dq)) + [(n, v, 0.0) for n, v in OTHERS.items()]
        rng.shuffle(entries)
        msgs.append((k, entries))

    # ---------------------------------------------------------------- the bag
    path = f"{OUT}/bag/bag_0.mcap"
    with open(path, "wb") as f:
        w = Writer(f)
        js = w.register_msgdef("sensor_msgs/msg/JointState", JOINT_STATE_MSG)
        st = w.register_msgdef("std_msgs/msg/String", "string data\n")
        seq = 0
        for k, entries in msgs:
            ns = T0 * 1_000_000_000 + k * TICK_NS
            if k % 10 == 5:
                msg = {
                    "header": {"stamp": {"sec": ns // 10**9, "nanosec": ns % 10**9}, "frame_id": ""},
                    "name": GRIPPER,
                    "position": [0.02, 0.02],
                    "velocity": [],
                    "effort": [],
                }
                w.write_message("/robot/joint_states", js, msg, log_time=ns + 1_000_000, publish_time=ns, sequence=seq)
                seq += 1
            if k % 10 == 0:
                w.write_message("/tracker/status", st, {"data": "tracking"}, log_time=ns + 500_000, publish_time=ns)
            msg = {
                "header": {"stamp": {"sec": ns // 10**9, "nanosec": ns % 10**9}, "frame_id": ""},
                "name": [e[0] for e in entries],
                "position": [e[1] for e in entries],
                "velocity": [e[2] for e in entries],
                "effort": [],
            }
            w.write_message("/robot/joint_states", js, msg, log_time=ns + 2_000_000, publish_time=ns, sequence=seq)
            seq += 1
        w.finish()
    count = n_ticks + len([k for k in range(n_ticks) if k % 10 == 5])
    start = T0 * 10**9
    dur = (n_ticks - 1) * TICK_NS + 2_000_000
    with open(f"{OUT}/bag/metadata.yaml", "w") as f:
        f.write(f"""rosbag2_bagfile_information:
  version: 8
  storage_identifier: mcap
  duration:
    nanoseconds: {dur}
  starting_time:
    nanoseconds_since_epoch: {start}
  message_count: {count + (n_ticks + 9) // 10}
  topics_with_message_count:
    - topic_metadata:
        name: /robot/joint_states
        type: sensor_msgs/msg/JointState
        serialization_format: cdr
        offered_qos_profiles: ""
        type_description_hash: ""
      message_count: {count}
    - topic_metadata:
        name: /tracker/status
        type: std_msgs/msg/String
        serialization_format: cdr
        offered_qos_profiles: ""
        type_description_hash: ""
      message_count: {(n_ticks + 9) // 10}
  compression_format: ""
  compression_mode: ""
  relative_file_paths:
    - bag_0.mcap
  files:
    - path: bag_0.mcap
      starting_time:
        nanoseconds_since_epoch: {start}
      duration:
        nanoseconds: {dur}
      message_count: {count + (n_ticks + 9) // 10}
  custom_data: ~
  ros_distro: jazzy
""")

    # ---------------------------------------------------------------- rostopic CSV
    n = len(msgs[0][1])
    head = ["%time", "field.header.seq", "field.header.stamp", "field.header.frame_id"]
    for f_ in ("name", "position", "velocity", "effort"):
        head += [f"field.{f_}{i}" for i in range(n)]
    with open(f"{OUT}/joint_states.csv", "w") as f:
        f.write(",".join(head) + "\n")
        for k, entries in msgs[:CSV_TICKS]:
            ns = T0 * 1_000_000_000 + k * TICK_NS
            row = [str(ns + 2_000_000), str(k), str(ns), ""]
            row += [e[0] for e in entries]
            row += [repr(round(float(e[1]), 12)) for e in entries]
            row += [repr(round(float(e[2]), 6)) for e in entries]
            row += ["0.0"] * n
            f.write(",".join(row) + "\n")

    # ---------------------------------------------------------------- the tracker
    # Sample s at 37 ms + s * 100 ms after T0 - 0.5 s, i.e. ms = -463 + 100 s.
    ms_list = [-463 + 100 * s for s in range(int((n_ticks - 1) / 10 * 10 + 10) + 1)]
    rows = []
    counts = {p: 0 for p, _, _ in windows}
    for ms in ms_list:
        tick = ms / 100.0
        if blocked[0] * 100 <= ms <= (blocked[1] + 1) * 100:
            continue
        q, _ = state(min(max(tick, 0.0), n_ticks - 1))
        p = fk(joints, q)
        rows.append((ms, p, p + nrng.normal(0.0, NOISE, 3)))
        for pose, a, b in windows:
            if a * 100 <= ms <= b * 100:
                counts[pose] += 1

    def js_time(ms):
        s = T0 + (ms // 1000)
        return f"{s}.{ms % 1000:03d}"

    def tr_time(ms):
        s = T0 - TRACKER_CLOCK + (ms // 1000)
        return f"{s}.{ms % 1000:03d}"

    with open(f"{OUT}/tracker.csv", "w") as f:
        f.write("time,x,y,z\n")
        for ms, _, noisy in rows:
            f.write(f"{js_time(ms)}," + ",".join(f"{v:.8f}" for v in noisy) + "\n")
    with open(f"{OUT}/tracker_mm.csv", "w") as f:
        f.write("Time [s],X [mm],Y [mm],Z [mm]\n")
        for ms, p, _ in rows:
            f.write(f"{tr_time(ms)}," + ",".join(f"{v * 1000:.7f}" for v in p) + "\n")

    with open(f"{OUT}/expected.csv", "w") as f:
        f.write("pose,start,end,tracker_samples," + ",".join(names) + ",x_true,y_true,z_true\n")
        for pose, a, b in windows:
            p = fk(joints, poses[pose])
            f.write(
                f"{pose},{js_time(a * 100)},{js_time(b * 100)},{counts[pose]},"
                + ",".join(repr(v) for v in poses[pose])
                + "".join(f",{float(v)!r}" for v in p) + "\n"
            )
    for name in ("bag/bag_0.mcap", "joint_states.csv", "tracker.csv", "tracker_mm.csv", "expected.csv"):
        print(f"{OUT}/{name}: {os.path.getsize(f'{OUT}/{name}')} bytes")
    print(f"{len(windows)} windows, {n_ticks} joint-state ticks, {len(rows)} tracker samples")


if __name__ == "__main__":
    main()
