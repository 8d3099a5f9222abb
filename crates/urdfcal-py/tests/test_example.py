"""examples/calibrate.py runs and writes what it says."""

import pathlib
import subprocess
import sys

EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "calibrate.py"


def test_example_runs(tmp_path):
    r = subprocess.run([sys.executable, str(EXAMPLE), str(tmp_path)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "verdict: usable" in r.stdout
    assert (tmp_path / "calibrated.urdf").read_text().startswith("<?xml") or (tmp_path / "calibrated.urdf").stat().st_size > 1000
    assert (tmp_path / "report.json").exists()
