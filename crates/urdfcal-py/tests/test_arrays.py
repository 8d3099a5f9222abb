"""Array layouts: C, Fortran, non-contiguous views all give the same result; wrong
shapes and dtypes a clear ValueError."""

import numpy as np
import pytest

import urdfcal


@pytest.fixture(scope="module")
def chain():
    return urdfcal.Robot.baxter().chain(tool=(0.0, 0.0, 0.05))


@pytest.fixture(scope="module")
def q():
    return np.random.default_rng(4).uniform(-1.5, 1.5, (64, 7))


LAYOUTS = {
    "C": lambda q: np.ascontiguousarray(q),
    "Fortran": lambda q: np.asfortranarray(q),
    "row-strided view": lambda q: np.repeat(q, 2, axis=0)[::2],
    "column-strided view": lambda q: np.repeat(q, 3, axis=1)[:, ::3],
    "reversed rows": lambda q: q[::-1].copy()[::-1],
    "transposed": lambda q: np.ascontiguousarray(q.T).T,
    "list": lambda q: q.tolist(),
}


@pytest.mark.parametrize("layout", LAYOUTS)
@pytest.mark.parametrize("fn", ["fk", "fk_frames", "position_jacobian"])
def test_layouts_agree(chain, q, layout, fn):
    view = LAYOUTS[layout](q)
    if not isinstance(view, list):
        assert np.array_equal(view, q)
    expected = getattr(chain, fn)(np.ascontiguousarray(q))
    got = getattr(chain, fn)(view)
    assert got.flags.c_contiguous
    assert np.array_equal(got, expected)


def test_does_not_modify_input(chain, q):
    f = np.asfortranarray(q)
    before = f.copy()
    chain.fk(f)
    assert np.array_equal(f, before) and f.flags.f_contiguous


@pytest.mark.parametrize(
    "bad,match",
    [
        (np.zeros((5, 6)), r"q: expected shape \(N, 7\)"),
        (np.zeros((5, 7, 1)), r"q: expected shape \(N, 7\)"),
        (np.zeros(7), r"reshape\(1, -1\)"),
        (np.zeros((5, 7), dtype=np.float32), "expected dtype float64, got float32"),
        (np.zeros((5, 7), dtype=np.int64), "expected dtype float64, got int64"),
        (np.full((2, 7), np.nan), r"q\[0, 0\]: NaN is not a finite number"),
        ([["a"] * 7], "numpy cannot convert"),
    ],
)
@pytest.mark.parametrize("fn", ["fk", "fk_frames", "position_jacobian"])
def test_bad_arrays(chain, bad, match, fn):
    with pytest.raises(ValueError, match=match):
        getattr(chain, fn)(bad)


def test_empty(chain):
    assert chain.fk(np.zeros((0, 7))).shape == (0, 3)
    assert chain.position_jacobian(np.zeros((0, 7))).shape == (0, 3, 66)


def test_calibrate_arrays_checked(chain, q):
    x = chain.fk(q)
    with pytest.raises(ValueError, match="q has 64 rows but x has 63"):
        urdfcal.calibrate(chain, q, x[:-1])
    with pytest.raises(ValueError, match=r"poses x: expected shape \(N, 3\)"):
        urdfcal.calibrate(chain, q, q)
    with pytest.raises(ValueError, match=r"sigma: expected 64 values"):
        urdfcal.calibrate(chain, q, x, sigma=np.ones(3))
