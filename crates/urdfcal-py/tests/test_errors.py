"""Every exception type, with the CLI's message and hint where the CLI has the case."""

import numpy as np
import pytest

import urdfcal


def cli_error(r):
    """(message, hint) of a CLI failure's stderr."""
    lines = r.stderr.splitlines()
    msg = next(l for l in lines if l.startswith("error: "))[len("error: "):]
    hint = next((l[len("hint: "):] for l in lines if l.startswith("hint: ")), None)
    return msg, hint


def test_hierarchy():
    for cls in (urdfcal.UrdfError, urdfcal.DataError, urdfcal.CalibrationError,
                urdfcal.OptionError, urdfcal.SimulationError, urdfcal.InternalError):
        assert issubclass(cls, urdfcal.Error)
    assert issubclass(urdfcal.ChainError, urdfcal.UrdfError)
    assert issubclass(urdfcal.UnusableFitError, urdfcal.CalibrationError)
    assert issubclass(urdfcal.OptionError, ValueError)
    e = urdfcal.InternalError("boom", "report it")
    assert str(e) == "boom\nhint: report it" and e.message == "boom" and e.hint == "report it"


def test_urdf_error_as_cli(cli, tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text('<robot name="r">\n  <link name="a"/>\n  <joint name="j" type="revolute">\n</robot>\n')
    with pytest.raises(urdfcal.UrdfError) as e:
        urdfcal.Robot.from_file(bad)
    r = cli("info", "--urdf", bad, check=False)
    assert r.returncode == 2
    assert cli_error(r)[0] == e.value.message
    with pytest.raises(urdfcal.UrdfError):
        urdfcal.Robot.from_string("<robot name='x'><link name='a'></robot>")


def test_chain_error_as_cli(cli):
    with pytest.raises(urdfcal.ChainError) as e:
        urdfcal.Robot.baxter().chain(tip="left_hand_lnk")
    r = cli("info", "--tip", "left_hand_lnk", check=False)
    msg, hint = cli_error(r)
    assert msg == e.value.message
    assert hint.replace("--tip", "tip=") == e.value.hint
    assert "left_hand_link" in e.value.message  # did you mean


def test_data_error_as_cli(cli, work):
    text = (work / "identify.csv").read_text().replace(",z,", ",zz,", 1)
    (work / "bad.csv").write_text(text)
    args = dict(urdf=work / "nominal.urdf", base="base", tip="left_wrist", poses=work / "bad.csv")
    with pytest.raises(urdfcal.DataError) as e:
        urdfcal.calibrate_files(**args)
    r = cli("calibrate", "--urdf", work / "nominal.urdf", "--base", "base", "--tip", "left_wrist",
            "--poses", work / "bad.csv", "--out", work / "o.urdf", check=False)
    assert r.returncode == 2
    msg, hint = cli_error(r)
    assert msg == e.value.message and "missing column 'z'" in msg
    assert hint.replace("--poses", "poses") == e.value.hint
    assert not (work / "o.urdf").exists()


def test_calibration_error_as_cli(cli, work):
    with pytest.raises(urdfcal.CalibrationError) as e:
        urdfcal.calibrate_files(urdf=work / "nominal.urdf", base="base", tip="left_wrist",
                                poses=work / "identify.csv", method="axis")
    r = cli("calibrate", "--urdf", work / "nominal.urdf", "--base", "base", "--tip", "left_wrist",
            "--poses", work / "identify.csv", "--method", "axis", "--out", work / "o.urdf", check=False)
    assert cli_error(r)[0] == e.value.message == "method 'axis' needs sweeps"
    chain = urdfcal.Robot.baxter().chain()
    with pytest.raises(urdfcal.CalibrationError):
        # Three poses cannot determine 30 parameters.
        urdfcal.calibrate(chain, np.zeros((3, 7)), np.zeros((3, 3)), method="lsq")


def test_unusable_fit_as_cli(cli, work):
    """Measurements shuffled against their joint vectors: the CLI exits 3, Python raises
    UnusableFitError with the same message; force=True returns the fit."""
    lines = (work / "identify.csv").read_text().splitlines()
    head, rows = lines[0], lines[1:]
    dof = 7
    cells = [r.split(",") for r in rows]
    shuffled = [c[:dof] + cells[(i + 7) % len(cells)][dof:] for i, c in enumerate(cells)]
    (work / "bad.csv").write_text("\n".join([head] + [",".join(c) for c in shuffled]) + "\n")
    args = dict(urdf=work / "nominal.urdf", base="base", tip="left_wrist", poses=work / "bad.csv")
    with pytest.raises(urdfcal.UnusableFitError) as e:
        urdfcal.calibrate_files(**args, out=work / "py.urdf")
    assert not (work / "py.urdf").exists()
    r = cli("calibrate", "--urdf", work / "nominal.urdf", "--base", "base", "--tip", "left_wrist",
            "--poses", work / "bad.csv", "--out", work / "o.urdf", check=False)
    assert r.returncode == 3
    assert cli_error(r)[0] == e.value.message
    assert e.value.causes and all(c in r.stderr for c in e.value.causes)
    cal = urdfcal.calibrate_files(**args, force=True)
    assert not cal.usable and cal.report["usability"]["forced"] is True


def test_option_errors():
    chain = urdfcal.Robot.baxter().chain()
    q, x = np.zeros((40, 7)), np.zeros((40, 3))
    with pytest.raises(urdfcal.OptionError, match="method: unknown value 'nope'") as e:
        urdfcal.calibrate(chain, q, x, method="nope")
    assert "lm" in e.value.hint
    with pytest.raises(ValueError):  # OptionError is a ValueError too
        urdfcal.calibrate(chain, q, x, sigma=-1.0)
    with pytest.raises(urdfcal.OptionError, match="params: "):
        urdfcal.calibrate(chain, q, x, params=["positions", "bogus"])
    with pytest.raises(urdfcal.OptionError, match="unknown option 'max_iter'"):
        urdfcal.calibrate(chain, q, x, max_iter=3)
    with pytest.raises(urdfcal.OptionError, match="kf_r must be positive"):
        urdfcal.calibrate(chain, q, x, method="kf", kf_r=0.0)
    with pytest.raises(urdfcal.OptionError, match="tool"):
        urdfcal.Robot.baxter().chain(tool=(1000.0, 0.0, 0.0))


def test_sigma_rot_is_checked_by_simulate_and_study():
    for call in (urdfcal.simulate, urdfcal.study):
        with pytest.raises(urdfcal.OptionError, match="sigma_rot must be between 0 and 1 rad, got 2"):
            call(scenario="random", base="base", tip="left_wrist", sigma_rot=2.0)
        with pytest.raises(urdfcal.OptionError, match="sigma_rot"):
            call(scenario="random", base="base", tip="left_wrist", sigma_rot=float("nan"))


def test_simulation_error():
    with pytest.raises(urdfcal.SimulationError) as e:
        urdfcal.simulate(base="base", tip="right_hand_link")
    assert "scenario='random'" in e.value.hint


def test_never_overwrites_an_input(work):
    with pytest.raises(urdfcal.OptionError, match="is an input"):
        urdfcal.calibrate_files(urdf=work / "nominal.urdf", base="base", tip="left_wrist",
                                poses=work / "identify.csv", out=work / "identify.csv")


def test_implausible_origin_as_cli(cli, tmp_path):
    bad = tmp_path / "far.urdf"
    bad.write_text(
        '<robot name="r">\n  <link name="a"/>\n  <link name="b"/>\n'
        '  <joint name="j" type="revolute">\n    <parent link="a"/>\n    <child link="b"/>\n'
        '    <origin xyz="0 0 250"/>\n    <axis xyz="0 0 1"/>\n'
        '    <limit lower="-1" upper="1" effort="1" velocity="1"/>\n  </joint>\n</robot>\n'
    )
    with pytest.raises(urdfcal.UrdfError) as e:
        urdfcal.Robot.from_file(bad)
    r = cli("info", "--urdf", bad, check=False)
    assert r.returncode == 2
    assert cli_error(r) == (e.value.message, e.value.hint)
    assert "plausibility limit of 100 m" in e.value.message
