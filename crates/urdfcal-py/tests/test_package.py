"""The installed package: stubs and py.typed shipped, docstrings on everything."""

import inspect
import pathlib

import urdfcal


def test_stubs_and_marker_installed():
    pkg = pathlib.Path(urdfcal.__file__).parent
    assert (pkg / "py.typed").exists()
    stub = (pkg / "_urdfcal.pyi").read_text()
    for name in urdfcal.__all__:
        if name[0].isupper() and not name.endswith("Error") or name in ("calibrate", "calibrate_files", "simulate", "compare", "plan", "torques"):
            assert name in stub, name


def test_docstrings_everywhere():
    missing = []
    for name in urdfcal.__all__:
        obj = getattr(urdfcal, name)
        if name == "__version__":
            continue
        if not inspect.getdoc(obj):
            missing.append(name)
        if inspect.isclass(obj):
            for attr, member in vars(obj).items():
                if attr.startswith("_"):
                    continue
                if not inspect.getdoc(member):
                    missing.append(f"{name}.{attr}")
    assert not missing, missing
