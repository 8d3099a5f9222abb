"""Forward kinematics against the committed Pinocchio golden data (computed with
Pinocchio, which shares no code with urdfcal), and the Jacobian's tool columns against
the tool frame's rotation."""

import json

import numpy as np
import pytest

import urdfcal
from conftest import BAXTER, DATA

GOLDEN = [
    (BAXTER, DATA / "golden_fk_baxter.json"),
    (DATA / "test_robot.urdf", DATA / "golden_fk_test_robot.json"),
]


def chains():
    for urdf, golden in GOLDEN:
        for c in json.loads(golden.read_text())["chains"]:
            yield pytest.param(urdf, c, id=f"{c['base']}->{c['tip']}")


def quat_to_matrix(q):
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


@pytest.mark.parametrize("urdf,golden", chains())
def test_fk_matches_pinocchio(urdf, golden):
    chain = urdfcal.Robot.from_file(urdf).chain(golden["base"], golden["tip"])
    assert chain.joint_names == golden["joints"]
    q = np.array([s["q"] for s in golden["samples"]])
    tip = [s["frames"][golden["tip"]] for s in golden["samples"]]
    p = np.array([f["translation"] for f in tip])
    r = np.array([f["rotation"] for f in tip])
    assert np.abs(chain.fk(q) - p).max() < 1e-12
    frames = chain.fk_frames(q)
    assert frames.shape == (len(q), 7)
    assert np.abs(frames[:, :3] - p).max() < 1e-12
    assert (frames[:, 6] >= 0).all()
    assert np.abs(np.linalg.norm(frames[:, 3:], axis=1) - 1).max() < 1e-12
    rot = np.array([quat_to_matrix(f[3:]) for f in frames])
    assert np.abs(rot - r).max() < 1e-12


@pytest.mark.parametrize("urdf,golden", chains())
def test_tool_point_and_jacobian(urdf, golden):
    """With a tool point t: fk = p_tip + R_tip t (Pinocchio's frames), and the columns
    tool.x, tool.y, tool.z of the position Jacobian are R_tip."""
    tool = (0.01, -0.02, 0.15)
    chain = urdfcal.Robot.from_file(urdf).chain(golden["base"], golden["tip"], tool=tool)
    q = np.array([s["q"] for s in golden["samples"]])
    tip = [s["frames"][golden["tip"]] for s in golden["samples"]]
    p = np.array([f["translation"] for f in tip])
    r = np.array([f["rotation"] for f in tip])
    expected = p + np.einsum("nij,j->ni", r, np.array(tool))
    assert np.abs(chain.fk(q) - expected).max() < 1e-12
    jac = chain.position_jacobian(q)
    names = chain.parameter_names
    assert jac.shape == (len(q), 3, len(names))
    cols = [names.index(n) for n in ("tool.x", "tool.y", "tool.z")]
    assert np.abs(jac[:, :, cols] - r).max() < 1e-12


def test_jacobian_joint_offsets_by_finite_differences():
    """An offset column of the parameter Jacobian is d fk / d q_j (an offset adds to the
    joint value): central differences of fk in q, which share no code with it."""
    chain = urdfcal.Robot.baxter().chain(tool=(0.0, 0.0, 0.1))
    q = np.random.default_rng(1).uniform(-1, 1, (20, chain.dof))
    jac = chain.position_jacobian(q)
    names = chain.parameter_names
    h = 1e-6
    for j, joint in enumerate(chain.joint_names):
        col = names.index(f"{joint}.offset")
        dq = np.zeros(chain.dof)
        dq[j] = h
        fd = (chain.fk(q + dq) - chain.fk(q - dq)) / (2 * h)
        assert np.abs(jac[:, :, col] - fd).max() < 1e-8, joint


def test_info_and_names():
    chain = urdfcal.Robot.baxter().chain()
    info = chain.info()
    assert info["base"] == "base" and info["tip"] == "left_hand_link"
    assert info["dof"] == 7 == len(chain.joint_names)
    assert [j["name"] for j in info["joints"]] == chain.joint_names
    # 7 slots per joint, base 6, tool 3, then one compliance per joint and the payload.
    assert info["n_parameters"] == len(chain.parameter_names) == 7 * 7 + 9 + 7 + 1
    assert chain.nominal_parameters.shape == (66,)
    assert chain.parameter_names[58] == "left_s0.compliance"
    assert chain.parameter_names[-1] == "payload.mass"


def test_many_poses_one_call():
    chain = urdfcal.Robot.baxter().chain()
    q = np.random.default_rng(2).uniform(-1, 1, (10_000, 7))
    p = chain.fk(q)
    assert p.shape == (10_000, 3) and p.flags.c_contiguous
    assert np.array_equal(p[1234], chain.fk(q[1234:1235])[0])
