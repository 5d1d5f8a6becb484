"""The JavaScript printed from the SymPy expressions (bikelib.javascript), without a browser.

The generated code is read back: each ``const name = expression;`` is
translated into Python (``Math.pow`` is ``pow``, the one conditional a
Python conditional) and evaluated in order, and the numbers must be those of
the library's own functions. So the printed formulas are the model's, entry
by entry; the browser tests (tests/browser/test_explorer.py) then run the
very file in Chromium.
"""

from __future__ import annotations

import math
import re
import types

import numpy as np
import pytest
import sympy as sm

import bikelib
from bikelib import javascript
from bikelib.geometry import bicycle_geometry
from bikelib.model import (
    QUANTITY_NAMES,
    canonical_matrices,
    characteristic_polynomial,
    intermediate_quantities,
)
from bikelib.parameters import PARAMETER_NAMES
from bikelib.stable_speeds import hurwitz_polynomials
from bikelib.symbolic import matrices_in_quantities, parameter_symbols, symbolic_matrices

ENTRIES = [f"{k}_{i}{j}" for k in javascript.MATRIX_NAMES for i in range(2) for j in range(2)]
COEFFICIENTS = ["a_40", "a_31", "a_20", "a_22", "a_11", "a_13", "a_00", "a_02", "a_04"]
HURWITZ = [f"h_{r}{n}" for r in range(5) for n in range(3)]

ASSIGNMENT = re.compile(r"^\s*const (\w+) = (.+);$", re.M)
TERNARY = re.compile(r"\(\((\w+) === (\w+)\) \? \((.+?)\) : \((.+?)\)\)")

#: What the printed expressions call: JavaScript's Math, in Python.
MATH = types.SimpleNamespace(pow=math.pow, sin=math.sin, cos=math.cos, sqrt=math.sqrt, max=max, PI=math.pi)


@pytest.fixture(scope="module")
def code() -> str:
    return javascript.javascript_model()


def assignments(code: str) -> list[tuple[str, str]]:
    """``(name, JavaScript expression)`` of the formulas of the generated code, in order.

    Left out: the constants (``Object.freeze(...)``) and the unpacking of the
    coefficients in ``hurwitz(a)`` (``const a_40 = a[4][0];``, the very numbers
    ``polynomial`` assigned).
    """
    return [
        (name, expr)
        for name, expr in ASSIGNMENT.findall(code)
        if not expr.startswith(("Object.", "[")) and not re.fullmatch(r"a\[\d\]\[\d\]", expr)
    ]


def as_python(expr: str) -> str:
    """A printed JavaScript expression as Python: the arithmetic is the same but for ``a ? b : c``."""
    python = TERNARY.sub(r"((\3) if \1 == \2 else (\4))", expr)
    assert "?" not in python and "===" not in python, expr
    return python


def evaluate(code: str, p: bikelib.BenchmarkParameters) -> dict[str, float]:
    """Every assignment of the generated code, evaluated in order for one bicycle."""
    names: dict[str, float] = {"Math": MATH, **p.to_dict()}
    for name, expr in assignments(code):
        names[name] = eval(as_python(expr), {"__builtins__": {}}, names)  # noqa: S307
    return names


def bicycles() -> list[bikelib.BenchmarkParameters]:
    """The benchmark, the thesis' masses, and a few random ones (deterministic)."""
    p = bikelib.benchmark()
    out = [
        p,
        p.replace(mB=50.0),
        p.replace(mB=180.0),
        p.replace(c=-0.02, lam=0.4, w=1.3),
        p.replace(IRyy=0.0),
    ]
    rng = np.random.default_rng(15)
    for _ in range(5):
        out.append(
            p.replace(mB=p.mB * rng.uniform(0.5, 2), w=p.w * rng.uniform(0.8, 1.3), lam=rng.uniform(0, 0.6))
        )
    return out


def test_the_code_assigns_every_quantity_entry_coefficient_and_condition(code):
    names = {name for name, _ in assignments(code)}
    missing = [n for n in (*QUANTITY_NAMES, *ENTRIES, *COEFFICIENTS, *HURWITZ) if n not in names]
    assert not missing
    for entry in ENTRIES:
        assert f"const {entry} = " in code
    assert "window" in code and "root.bikelibModel" in code
    # every parameter is unpacked by name, and nothing is read from anywhere else
    assert all(name in code for name in PARAMETER_NAMES)
    assert "fetch(" not in code and "http" not in code and "import " not in code


def test_the_code_is_printed_from_the_symbolic_expressions(code):
    """The entries are the SymPy expressions of bikelib.symbolic, printed."""
    js = dict(javascript.javascript_assignments()["matrices"])
    rename = {getattr(parameter_symbols(), n): sm.Symbol(n, real=True) for n in PARAMETER_NAMES}
    in_q = matrices_in_quantities()
    assert js["K0_00"] == "mT*zT" and js["C1_00"] == "0" and js["K2_10"] == "0"
    for name in ENTRIES:
        k, i, j = name[:-3], int(name[-2]), int(name[-1])
        assert f"const {name} = {js[name]};" in code
        assert (in_q[k][i, j] == 0) == (js[name] == "0")
    # the parameters appear under their own names: lam, not \lambda
    assert "Math.sin(lam)" in code and "\\lambda" not in code
    assert rename  # the renaming maps all 26


@pytest.mark.parametrize("p", bicycles(), ids=lambda p: f"mB={p.mB:.4g},w={p.w:.4g},lam={p.lam:.3g}")
def test_evaluating_the_printed_code_gives_the_library_numbers(code, p):
    names = evaluate(code, p)
    q = intermediate_quantities(p)
    for name in QUANTITY_NAMES:
        assert names[name] == pytest.approx(float(q[name]), rel=1e-13, abs=1e-15), name
    for matrix, expected in zip(javascript.MATRIX_NAMES, canonical_matrices(p)):
        got = np.array([[names[f"{matrix}_{i}{j}"] for j in range(2)] for i in range(2)])
        np.testing.assert_allclose(got, expected, rtol=1e-13, atol=1e-14 * np.abs(expected).max())
    a = characteristic_polynomial(p)
    for name in COEFFICIENTS:
        k, j = int(name[2]), int(name[3])
        assert names[name] == pytest.approx(a[k, j], rel=1e-12, abs=1e-12 * np.abs(a).max()), name
    h = hurwitz_polynomials(p)
    for name in HURWITZ:
        r, n = int(name[2]), int(name[3])
        assert names[name] == pytest.approx(h[r, n], rel=1e-11, abs=1e-12 * np.abs(h[r]).max()), name
    for point, (x, height) in bicycle_geometry(p).items():  # printed from side_view_points
        assert [names[f"{point}_x"], names[f"{point}_y"]] == pytest.approx([x, height], rel=1e-13, abs=1e-15)


def test_the_symbolic_polynomial_is_the_library_polynomial():
    """characteristic_coefficients, evaluated by lambdify on the benchmark's matrices."""
    entries = javascript.entry_symbols()
    g = sm.Symbol("g", real=True)
    symbols = [s for k in javascript.MATRIX_NAMES for s in entries[k]] + [g]
    for zeros in (True, False):
        coeffs = javascript.characteristic_coefficients(zeros=zeros)
        f = sm.lambdify(symbols, [coeffs[k] for k in coeffs])
        for p in bicycles()[:4]:
            values = [x for m in canonical_matrices(p) for x in m.ravel()] + [p.g]
            a = characteristic_polynomial(p)
            np.testing.assert_allclose(
                f(*values), [a[k] for k in coeffs], rtol=1e-12, atol=1e-12 * np.abs(a).max()
            )


def test_the_symbolic_matrices_are_those_the_code_is_printed_from():
    """matrices_in_quantities with the quantities put back is symbolic_matrices (one source)."""
    p_sym = parameter_symbols()
    in_q = matrices_in_quantities(p_sym)
    exact = symbolic_matrices(p_sym)
    from bikelib.symbolic import quantity_symbols

    quantities = intermediate_quantities(p_sym, sm.sin, sm.cos)
    back = {s: quantities[n] for n, s in quantity_symbols().items()}
    subs = {getattr(p_sym, n): v for n, v in bikelib.benchmark().to_dict().items()}
    for k in javascript.MATRIX_NAMES:
        for i in range(2):
            for j in range(2):
                lhs = float(in_q[k][i, j].xreplace(back).xreplace(subs))
                rhs = float(exact[k][i, j].xreplace(subs))
                assert lhs == pytest.approx(rhs, rel=1e-13, abs=1e-13)


def test_a_skate_has_no_spin_in_the_printed_code(code):
    """A wheel of zero radius (and spin inertia) gives 0, not 0/0, in the printed quotient."""
    assert "const SR = ((rR === 0) ? (0) : (IRyy/rR));" in code
    assert "const SF = ((rF === 0) ? (0) : (IFyy/rF));" in code
    skate = bikelib.benchmark().to_dict() | {"rF": 0.0, "IFyy": 0.0}
    names: dict[str, float] = {"Math": MATH, **skate}
    for name, expr in assignments(code):
        if name in QUANTITY_NAMES:
            names[name] = eval(as_python(expr), {"__builtins__": {}}, names)  # noqa: S307
    assert names["SF"] == 0.0 and names["SR"] == pytest.approx(0.12 / 0.3)


def test_the_site_constants_are_the_library_data():
    c = javascript.site_constants()
    assert c["benchmark"] == bikelib.benchmark().to_dict()
    from bikelib.thesis import THESIS_TABLE_2

    assert [row[0] for row in c["thesis_table_2"]] == list(THESIS_TABLE_2)
    assert set(c["mode_colors"]) == {"weave", "capsize", "caster"}
    assert all(re.fullmatch(r"#[0-9a-f]{6}", v) for v in c["mode_colors"].values())


def test_write_javascript_model(tmp_path, code):
    out = javascript.write_javascript_model(tmp_path / "_static" / "bikelib_model.js")
    assert out.read_text(encoding="utf-8") == code
