"""Calibration from Python equals the CLI's on the same files (to 1e-12), arrays equal
files, noise-free data is recovered, the outputs (URDF patch, corrections) match."""

import json
import math

import numpy as np
import pytest

import urdfcal
from conftest import DATA

CHAIN = ["--base", "base", "--tip", "left_wrist"]


def tool_of(d):
    return tuple(json.loads((d / "truth.json").read_text())["tool"])


def close(a, b, path=""):
    """Equal structures; floats to 1e-12 (absolute or relative)."""
    if isinstance(a, float) or isinstance(b, float):
        assert isinstance(a, (int, float)) and isinstance(b, (int, float)), path
        assert math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12), f"{path}: {a} != {b}"
    elif isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), f"{path}: {a.keys()} != {b.keys()}"
        for k in a:
            close(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            close(x, y, f"{path}[{i}]")
    else:
        assert a == b, f"{path}: {a!r} != {b!r}"


@pytest.mark.parametrize("method", ["lm", "ekf", "lsq", "axis+kf"])
def test_calibrate_files_equals_cli(cli, work, method):
    tool = ",".join(map(repr, tool_of(work)))
    files = dict(urdf=work / "nominal.urdf", poses=work / "identify.csv",
                 sweeps=work / "sweeps.csv", validate=work / "validate.csv")
    args = ["calibrate", "--urdf", files["urdf"], *CHAIN, "--tool", tool, "--poses", files["poses"],
            "--sweeps", files["sweeps"], "--validate", files["validate"], "--method", method,
            "--out", work / "cli.urdf", "--report", work / "cli.json", "--json"]
    r = cli(*args)
    cli_report = json.loads(r.stdout)
    cal = urdfcal.calibrate_files(**files, base="base", tip="left_wrist", tool=tool_of(work),
                                  method=method, out=work / "py.urdf", report=work / "py.json")
    py_report = cal.report
    assert cli_report.pop("out_file").endswith("cli.urdf")
    assert py_report.pop("out_file").endswith("py.urdf")
    close(cli_report, py_report)
    close(json.loads((work / "py.json").read_text()), json.loads(cal.report_json))
    assert (work / "py.urdf").read_bytes() == (work / "cli.urdf").read_bytes()
    assert cal.usable and cal.method == method
    for p in cli_report["parameters"]:
        est, _ = cal.parameters[p["name"]]
        assert abs(est - p["estimate"]) <= 1e-12


def read_poses(path, dof=7):
    names = path.read_text().splitlines()[0].split(",")
    a = np.loadtxt(path, delimiter=",", skiprows=1)
    return a[:, :dof], a[:, [names.index(c) for c in "xyz"]], a[:, names.index("sigma")]


def test_arrays_equal_files(work):
    robot = urdfcal.Robot.from_file(work / "nominal.urdf")
    chain = robot.chain("base", "left_wrist", tool=tool_of(work))
    q, x, s = read_poses(work / "identify.csv")
    qv, xv, _ = read_poses(work / "validate.csv")
    from_arrays = urdfcal.calibrate(chain, q, x, sigma=s, sweeps=work / "sweeps.csv", validate=(qv, xv))
    from_files = urdfcal.calibrate_files(urdf=work / "nominal.urdf", base="base", tip="left_wrist",
                                         tool=tool_of(work), poses=work / "identify.csv",
                                         sweeps=work / "sweeps.csv", validate=work / "validate.csv")
    assert from_arrays.estimated == from_files.estimated
    for name, (v, se) in from_files.parameters.items():
        w, sw = from_arrays.parameters[name]
        assert abs(v - w) <= 1e-12, name
        assert (se is None) == (sw is None)
        if se is not None:
            assert math.isclose(se, sw, rel_tol=1e-12), name
    assert from_arrays.urdf == from_files.urdf
    e = from_arrays.errors(qv, xv)
    assert e.shape == (len(qv),)
    assert np.allclose(e, np.linalg.norm(from_arrays.predict(qv) - xv, axis=1), rtol=0, atol=1e-15)
    stats = from_files.report["validate"]["after"]["vs_measured"]
    assert math.isclose(e.mean(), stats["mean_m"], rel_tol=1e-12)


@pytest.mark.parametrize("method", ["lm", "lsq"])
def test_noise_free_recovery(tmp_path, method):
    """Noise-free simulated data (the test robot: tilted axes, a prismatic joint; origins
    and tool off by 2 mm) is recovered to 1e-9 on held-out poses."""
    robot = urdfcal.Robot.from_file(DATA / "test_robot.urdf")
    sim = urdfcal.simulate(scenario="random", robot=robot, base="world", tip="tool_link",
                           tool=(0.01, 0.02, 0.05), sigma_pos=2e-3, sigma_rot=0.0,
                           noise=0.0, tracker_noise=0.0, sweep_points=10, seed=9)
    chain = sim["chain"]
    ident, val = sim["identify"], sim["validate"]
    assert np.abs(ident["x"] - ident["x_true"]).max() == 0
    cal = urdfcal.calibrate(chain, ident["q"], ident["x"], method=method)
    assert cal.usable
    err = cal.errors(val["q"], val["x_true"])
    assert err.max() < 1e-9, err.max()
    # The nominal model is off by millimetres: the fit did something.
    assert np.linalg.norm(chain.fk(val["q"]) - val["x_true"], axis=1).mean() > 1e-3
    out = tmp_path / "cal.urdf"
    cal.write_urdf(out)
    assert out.read_text() == cal.urdf
    assert cal.corrections == {"origins": cal.report["origins"]}
    # The written URDF with the estimated tool predicts as the calibration does, up to
    # the 9 decimals of the patched origins.
    est = cal.parameters
    tool = tuple(est[f"tool.{a}"][0] for a in "xyz")
    recal = urdfcal.Robot.from_file(out).chain("world", "tool_link", tool=tool)
    assert np.abs(recal.fk(val["q"]) - cal.predict(val["q"])).max() < 1e-8


def test_write_urdf_is_the_cli_patch(cli, work):
    """Calibration.write_urdf writes the same bytes as `calibrate --out`."""
    r = cli("calibrate", "--urdf", work / "nominal.urdf", *CHAIN, "--poses", work / "identify.csv",
            "--out", work / "cli.urdf")
    assert r.returncode == 0
    cal = urdfcal.calibrate_files(urdf=work / "nominal.urdf", base="base", tip="left_wrist",
                                  poses=work / "identify.csv")
    cal.write_urdf(work / "py.urdf")
    assert (work / "py.urdf").read_bytes() == (work / "cli.urdf").read_bytes()
    # apply --corrections on the nominal URDF gives the same file again.
    (work / "corr.json").write_text(json.dumps(cal.corrections))
    cli("apply", "--urdf", work / "nominal.urdf", "--corrections", work / "corr.json",
        "--out", work / "applied.urdf")
    assert (work / "applied.urdf").read_bytes() == (work / "cli.urdf").read_bytes()


def test_compare_plan_torques(work):
    chain = urdfcal.Robot.from_file(work / "nominal.urdf").chain("base", "left_wrist", tool=tool_of(work))
    q, x, _ = read_poses(work / "identify.csv")
    qv, xv, _ = read_poses(work / "validate.csv")
    cmp = urdfcal.compare(chain, q, x, qv, xv, sweeps=work / "sweeps.csv", methods="paper")
    names = [m["name"] for m in cmp["methods"]]
    assert names and all("validate" in m or "error" in m for m in cmp["methods"])
    before = cmp["before"]["vs_measured"]["mean_m"]
    ok = [m for m in cmp["methods"] if "validate" in m]
    assert ok and min(m["validate"]["vs_measured"]["mean_m"] for m in ok) < before
    planned = urdfcal.plan(chain, poses=12, candidates=300, seed=1)
    assert planned.shape == (12, 7)
    t = urdfcal.torques(urdfcal.Robot.baxter().chain(), np.zeros((2, 7)))
    assert t.shape == (2, 7) and np.isfinite(t).all() and np.abs(t).max() > 0.1
    # Gravity torques are linear in g.
    t2 = urdfcal.torques(urdfcal.Robot.baxter().chain(), np.zeros((2, 7)), gravity=(0, 0, -19.62))
    assert np.allclose(t2, 2 * t, rtol=1e-12, atol=1e-12)


def test_gil_released_threads_agree():
    """Calibrations from several threads at once give the same result as one alone (the
    GIL is released while they run)."""
    from concurrent.futures import ThreadPoolExecutor

    sim = urdfcal.simulate(n_identify=60, n_validate=10, seed=2)
    chain, ident = sim["chain"], sim["identify"]
    one = urdfcal.calibrate(chain, ident["q"], ident["x"]).parameter_vector
    with ThreadPoolExecutor(3) as ex:
        many = list(ex.map(lambda _: urdfcal.calibrate(chain, ident["q"], ident["x"]).parameter_vector, range(3)))
    for m in many:
        assert np.array_equal(m, one)


def test_study_equals_cli(cli):
    """urdfcal.study runs the same seeded trials as `urdfcal study` (in parallel; the
    rows, the estimation bounds' too, are the same medians and bands to 1e-12)."""
    r = cli("study", "--trials", 3, "--n-identify", 60, "--n-validate", 40, "--seed", 5, "--json")
    rows = json.loads(r.stdout)["rows"]
    st = urdfcal.study(trials=3, n_identify=60, n_validate=40, seed=5)
    assert [t["seed"] for t in st["trials"]] == [5, 6, 7]
    assert [row["name"] for row in st["rows"]] == [row["name"] for row in rows]
    assert sum(row["name"].startswith("estimation bound") for row in st["rows"]) == 2
    for mine, theirs in zip(st["rows"], rows):
        assert mine["failed"] == theirs["failed"]
        assert (mine["error"] is None) == (mine["failed"] == 0), mine
        for key in ("vs_measured_mean_m", "vs_truth_mean_m"):
            got = dict(zip(("median", "p5", "p95"), mine[key]))
            close(theirs[key], got, f"{mine['name']}.{key}")


def test_study_bound_rows_are_the_trials_bounds():
    """The bound rows of urdfcal.study: numpy's median and 5/95 % percentiles (linear)
    of the trials' own bounds, under the labels with the trials' parameter counts."""
    st = urdfcal.study(trials=4, n_identify=60, n_validate=30, seed=11)
    rows = {row["name"]: row for row in st["rows"]}
    for key, label in (("bound", "estimation bound (paper's {} positions)"),
                       ("lm_bound", "estimation bound (lm's {} parameters)")):
        bounds = [t[key] for t in st["trials"]]
        assert all(b is not None for b in bounds), key
        counts = {b["parameters"] for b in bounds}
        assert len(counts) == 1, counts
        row = rows[label.format(counts.pop())]
        assert row["failed"] == 0 and row["error"] is None
        for col in ("vs_measured_mean_m", "vs_truth_mean_m"):
            v = np.array([b[col] for b in bounds])
            want = (np.median(v), np.percentile(v, 5), np.percentile(v, 95))
            for got, w in zip(row[col], want):
                assert math.isclose(got, w, rel_tol=1e-12, abs_tol=1e-15), (key, col, row[col], want)
            assert 0 < row[col][1] <= row[col][0] <= row[col][2]


def test_text_outputs_equal_cli(cli, work):
    """markdown(), xacro_properties(), yaml_properties() are the CLI's --markdown,
    --xacro-properties and --yaml files."""
    cli("calibrate", "--urdf", work / "nominal.urdf", *CHAIN, "--poses", work / "identify.csv",
        "--out", work / "o.urdf", "--markdown", work / "s.md", "--xacro-properties", work / "p.xacro",
        "--yaml", work / "p.yaml")
    cal = urdfcal.calibrate_files(urdf=work / "nominal.urdf", base="base", tip="left_wrist",
                                  poses=work / "identify.csv", out=work / "o.urdf2")
    assert cal.xacro_properties() == (work / "p.xacro").read_text()
    assert cal.yaml_properties() == (work / "p.yaml").read_text()
    md = (work / "s.md").read_text()
    assert cal.markdown().replace("o.urdf2", "o.urdf") == md


def test_forced_report_equals_cli(cli, work):
    """A refused fit with force: the report (forced, the written URDF's fingerprint)
    equals `calibrate --force`'s."""
    lines = (work / "identify.csv").read_text().splitlines()
    cells = [r.split(",") for r in lines[1:]]
    shuffled = [c[:7] + cells[(i + 7) % len(cells)][7:] for i, c in enumerate(cells)]
    (work / "bad.csv").write_text("\n".join([lines[0]] + [",".join(c) for c in shuffled]) + "\n")
    r = cli("calibrate", "--urdf", work / "nominal.urdf", *CHAIN, "--poses", work / "bad.csv",
            "--out", work / "cli.urdf", "--force", "--json", check=False)
    assert r.returncode == 3
    theirs = json.loads(r.stdout)
    cal = urdfcal.calibrate_files(urdf=work / "nominal.urdf", base="base", tip="left_wrist",
                                  poses=work / "bad.csv", out=work / "py.urdf", force=True)
    mine = cal.report
    assert mine["usability"]["forced"] is True and not cal.usable
    assert theirs.pop("out_file").endswith("cli.urdf") and mine.pop("out_file").endswith("py.urdf")
    close(theirs, mine)
    assert (work / "py.urdf").read_bytes() == (work / "cli.urdf").read_bytes()


def test_gil_is_released():
    """While a study runs in a thread, the main thread keeps running Python code."""
    import threading
    import time

    done = threading.Event()
    t = threading.Thread(target=lambda: (urdfcal.study(trials=12, n_identify=60, n_validate=20), done.set()))
    start = time.perf_counter()
    t.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    elapsed = time.perf_counter() - start
    # With the GIL held for the whole study, the loop would run once or twice.
    assert ticks >= 10, (ticks, elapsed)
