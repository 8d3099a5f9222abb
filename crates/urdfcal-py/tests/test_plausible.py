"""The CLI's plausibility checks and chain hints in Python: the same message where the
CLI refuses (an exception), the same text where it warns (a Python warning)."""

import warnings

import numpy as np
import pytest

import urdfcal

from test_errors import cli_error

FREE_JOINT_URDF = (
    '<robot name="r">\n  <link name="a"/>\n  <link name="b"/>\n'
    '  <joint name="j" type="revolute">\n    <parent link="a"/>\n    <child link="b"/>\n'
    '    <axis xyz="0 0 1"/>\n  </joint>\n</robot>\n'
)


def cli_warnings(r):
    return [l[len("warning: "):] for l in r.stderr.splitlines() if l.startswith("warning: ")]


def set_cell(path, out, row, column, value):
    """Copies CSV `path` to `out` with cell (`row` of the data, `column` name) = value."""
    lines = path.read_text().splitlines()
    head = lines[0].split(",")
    cells = lines[1 + row].split(",")
    cells[head.index(column)] = value
    lines[1 + row] = ",".join(cells)
    out.write_text("\n".join(lines) + "\n")


def test_joint_value_beyond_the_limit_in_a_file_as_cli(cli, work):
    set_cell(work / "identify.csv", work / "bad.csv", 4, "left_e0", "20000")
    args = dict(urdf=work / "nominal.urdf", base="base", tip="left_wrist")
    with pytest.raises(urdfcal.DataError) as e:
        urdfcal.calibrate_files(**args, poses=work / "bad.csv")
    r = cli("calibrate", "--urdf", work / "nominal.urdf", "--base", "base", "--tip", "left_wrist",
            "--poses", work / "bad.csv", "--out", work / "o.urdf", check=False)
    assert r.returncode == 2
    msg, hint = cli_error(r)
    assert msg == e.value.message
    assert "bad.csv:6: column 'left_e0': joint value 20000 is beyond the plausibility limit" in msg
    assert hint.replace("--poses", "poses=") == e.value.hint
    assert e.value.hint == "the file given with poses= must hold joint values in radians (metres)"
    with pytest.raises(urdfcal.DataError) as v:
        urdfcal.calibrate_files(**args, poses=work / "identify.csv", validate=work / "bad.csv")
    assert v.value.message == msg and "validate=" in v.value.hint
    assert not (work / "o.urdf").exists()


def test_joint_value_beyond_the_limit_in_an_array():
    chain = urdfcal.Robot.baxter().chain()
    q = np.zeros((3, 7))
    q[1, 2] = -2e4
    names = chain.joint_names
    want = (f"q[1, 2]: joint '{names[2]}': joint value -20000 is beyond the plausibility limit "
            "of ±10000 (rad, or m for prismatic joints)")
    for call in (chain.fk, chain.fk_frames, chain.position_jacobian,
                 lambda q: urdfcal.torques(chain, q)):
        with pytest.raises(urdfcal.DataError) as e:
            call(q)
        assert e.value.message == want
        assert e.value.hint == "q must hold joint values in radians (metres)"
    q[1, 2] = 1e4  # at the limit: accepted
    assert chain.fk(q).shape == (3, 3)
    q[1, 2] = 2e4
    with pytest.raises(urdfcal.DataError, match=r"poses q\[1, 2\]"):
        urdfcal.calibrate(chain, q, np.zeros((3, 3)))


def test_urdf_warnings_as_cli(cli, tmp_path):
    f = tmp_path / "free.urdf"
    f.write_text(FREE_JOINT_URDF)
    with pytest.warns(UserWarning) as w:
        urdfcal.Robot.from_file(f)
    r = cli("info", "--urdf", f, check=False)
    assert r.returncode == 0, r.stderr
    want = cli_warnings(r)
    assert len(want) == 1 and "revolute joint 'j' has no <limit>" in want[0]
    assert [str(x.message) for x in w] == want
    x = tmp_path / "x.urdf"
    x.write_text(FREE_JOINT_URDF.replace(
        '<robot name="r">', '<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
        '  <xacro:property name="l" value="1"/>'))
    with pytest.warns(UserWarning) as w:
        urdfcal.Robot.from_string(x.read_text(), file_name=str(x))
    want = cli_warnings(cli("info", "--urdf", x, check=False))
    assert len(want) == 2 and "xacro element(s) (first <xacro:property>)" in want[0]
    assert [str(m.message) for m in w] == want
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        urdfcal.Robot.baxter()  # the embedded robot: no warning


def test_values_beyond_the_urdf_limits_warn_as_cli(cli, work):
    lower, upper = next(j["limits"] for j in urdfcal.Robot.baxter().chain().info()["joints"]
                        if j["name"] == "left_s0")
    set_cell(work / "identify.csv", work / "wide.csv", 2, "left_s0", repr(upper + 0.3))
    with pytest.warns(UserWarning) as w:
        urdfcal.calibrate_files(urdf=work / "nominal.urdf", base="base", tip="left_wrist",
                                poses=work / "wide.csv", force=True)
    r = cli("fk", "--urdf", work / "nominal.urdf", "--base", "base", "--tip", "left_wrist",
            "--joints", work / "wide.csv", "--out", work / "fk.csv", check=False)
    assert r.returncode == 0, r.stderr
    want = [m for m in cli_warnings(r) if "beyond the URDF limits" in m]
    assert len(want) == 1 and "left_s0 in 1 of" in want[0]
    assert want[0] in [str(m.message) for m in w]


def test_chain_hints_as_cli(cli):
    robot = urdfcal.Robot.baxter()
    for kw, flags in [
        (dict(base="nope"), ["--base", "nope"]),
        (dict(base="left_hand_link", tip="base"), ["--base", "left_hand_link", "--tip", "base"]),
        (dict(base="left_hand_link", tip="nope"), ["--base", "left_hand_link", "--tip", "nope"]),
    ]:
        with pytest.raises(urdfcal.ChainError) as e:
            robot.chain(**kw)
        msg, hint = cli_error(cli("info", *flags, check=False))
        assert msg == e.value.message
        assert hint.replace("--base", "base=").replace("--tip", "tip=") == e.value.hint, kw
    with pytest.raises(urdfcal.ChainError) as e:
        robot.chain(base="left_hand_link", tip="base")
    assert e.value.hint == "swap base= and tip="


def test_calibrate_files_chain_error_has_the_hint(work):
    with pytest.raises(urdfcal.ChainError) as e:
        urdfcal.calibrate_files(urdf=work / "nominal.urdf", base="base", tip="left_wrst",
                                poses=work / "identify.csv")
    assert e.value.hint.startswith("choose tip= among the links reachable from 'base': ")


def sweeps_arrays(path, chain):
    """The sweeps CSV as the dict of arrays `calibrate(sweeps=...)` takes."""
    import csv
    with open(path) as f:
        rows = list(csv.DictReader(f))
    d = {
        "joint": [r["joint"] for r in rows],
        "q": np.array([[float(r[j]) for j in chain.joint_names] for r in rows]),
        "x": np.array([[float(r[c]) for c in "xyz"] for r in rows]),
    }
    if "target" in rows[0]:
        d["target"] = [r["target"] for r in rows]
    return d


def test_sweeps_as_arrays_equal_the_file(work):
    from test_calibrate import read_poses, tool_of
    chain = urdfcal.Robot.from_file(work / "nominal.urdf").chain("base", "left_wrist",
                                                                 tool=tool_of(work))
    q, x, s = read_poses(work / "identify.csv")
    sw = sweeps_arrays(work / "sweeps.csv", chain)
    for method in ("axis", "lm"):
        a = urdfcal.calibrate(chain, q, x, sigma=s, method=method, sweeps=sw, force=True)
        f = urdfcal.calibrate(chain, q, x, sigma=s, method=method, sweeps=work / "sweeps.csv",
                              force=True)
        assert a.estimated == f.estimated
        assert np.array_equal(a.parameter_vector, f.parameter_vector), method
    bad = dict(sw, q=sw["q"].copy())
    bad["q"][3, 0] = 5e4
    with pytest.raises(urdfcal.DataError, match=r"sweeps q\[3, 0\]"):
        urdfcal.calibrate(chain, q, x, method="axis", sweeps=bad)
    with pytest.raises(urdfcal.OptionError, match="one of each per measured point"):
        urdfcal.calibrate(chain, q, x, method="axis", sweeps=dict(sw, joint=sw["joint"][:-1]))
    with pytest.raises(urdfcal.OptionError, match="a CSV path or a dict"):
        urdfcal.calibrate(chain, q, x, method="axis", sweeps={"q": sw["q"]})
