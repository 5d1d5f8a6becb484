"""The symbolic matrices: same formulas as the numbers, exact values, structure."""

import numpy as np
import pytest
import sympy as sm

import bikelib
from bikelib import symbolic

from .reference import C1_PUB, K0_PUB, K2_PUB, M_PUB

NAMES = ("M", "C1", "K0", "K2")


@pytest.fixture(scope="module")
def numeric_from_symbolic():
    """The symbolic matrices turned into one NumPy function of the 26 parameters."""
    p = symbolic.parameter_symbols()
    syms = [getattr(p, n) for n in bikelib.PARAMETER_NAMES]
    mats = symbolic.symbolic_matrices(p)
    return sm.lambdify(syms, [mats[k] for k in NAMES], "numpy")


def test_symbolic_and_numeric_agree_on_random_bicycles(random_bicycles, numeric_from_symbolic):
    assert len(random_bicycles) >= 50
    for bike in random_bicycles:
        values = [getattr(bike, n) for n in bikelib.PARAMETER_NAMES]
        symbolic_values = numeric_from_symbolic(*values)
        for name, sym, num in zip(NAMES, symbolic_values, bikelib.canonical_matrices(bike)):
            np.testing.assert_allclose(
                np.asarray(sym, dtype=float), num, rtol=1e-12, atol=1e-12, err_msg=f"{name} of {bike}"
            )


@pytest.mark.parametrize("name, published", [("M", M_PUB), ("C1", C1_PUB), ("K0", K0_PUB), ("K2", K2_PUB)])
def test_thirty_digits_agree_with_the_published_fourteen(name, published):
    exact = symbolic.exact_matrices(30)[name]
    for i in range(2):
        for j in range(2):
            value = exact[i, j]
            pub = published[i][j]
            if pub == 0.0:
                assert value == 0
            else:
                # 14 significant digits published: agreement to a few units in the 14th
                assert abs(float(value) - pub) <= 5e-14 * abs(pub), (name, i, j, value, pub)
                # and the value really carries 30 significant digits
                assert isinstance(value, sm.Float) and value._prec >= 99


def test_exact_values_of_the_rational_entries():
    exact = symbolic.exact_matrices(30)
    subs = symbolic.exact_benchmark_values()
    m = symbolic.symbolic_matrices()
    # M_phiphi = I_Txx and K0_phiphi = m_T z_T are rational: exactly the published decimals
    assert sm.nsimplify(m["M"][0, 0].xreplace(subs)) == sm.Rational("80.81722")
    assert m["K0"][0, 0].xreplace(subs) == sm.Rational("-80.95")
    assert exact["K0"][0, 0] == sm.Float("-80.95", 30)


def test_exact_matrices_refuse_too_few_digits():
    with pytest.raises(ValueError, match=r"digits = 5: must be an integer >= 15"):
        symbolic.exact_matrices(5)


def test_symmetry():
    m = symbolic.symbolic_matrices()
    assert {k: symbolic.is_symmetric(v) for k, v in m.items()} == {
        "M": True,
        "C1": False,
        "K0": True,
        "K2": False,
    }
    with pytest.raises(ValueError, match="must be square"):
        symbolic.is_symmetric(sm.Matrix([[1, 2, 3]]))


def test_vanishing_entries():
    assert symbolic.vanishing_entries() == [("C1", 0, 0), ("K2", 0, 0), ("K2", 1, 0)]


def test_parameter_dependence():
    table = symbolic.dependence_table()
    used = set().union(*table.values())
    # g multiplies K0 outside the matrices; the y-inertias of the frames never enter
    assert set(bikelib.PARAMETER_NAMES) - used == {"g", "IByy", "IHyy"}
    # K0 (gravity) involves no moment of inertia at all
    k0 = set().union(*(v for k, v in table.items() if k[0] == "K0"))
    assert not any(n.startswith("I") for n in k0)
    # the wheels' spin inertias enter only the velocity terms C1 and K2
    for key, names in table.items():
        if key[0] in ("M", "K0"):
            assert not names & {"IRyy", "IFyy"}, key
    assert {"IRyy", "IFyy"} <= table["C1", 1, 0]
    # C1_deltaphi = -(mu S_T + S_F cos(lam)): geometry and spin inertias, no mass
    assert table["C1", 1, 0] == {"IFyy", "IRyy", "c", "lam", "rF", "rR", "w"}


def test_dependence_ignores_a_symbol_that_cancels():
    p = symbolic.parameter_symbols()
    expr = p.mB * p.w / p.w + p.c - p.c * (1 + p.mR) + p.c * p.mR  # only mB survives
    assert symbolic.parameter_dependence(expr) == {"mB"}
    with pytest.raises(ValueError, match="expr contains q: not parameter symbols"):
        symbolic.parameter_dependence(sm.Symbol("q") + p.w)


def test_quantity_definitions_reproduce_the_quantities():
    """Substituting the definitions back into each other gives the full expressions."""
    defs = symbolic.quantity_definitions()
    syms = symbolic.quantity_symbols()
    full = symbolic.symbolic_quantities()
    subs = symbolic.exact_benchmark_values()
    values = {}
    for name, expr in defs.items():
        value = expr.xreplace({syms[k]: values[k] for k in values}).xreplace(subs)
        values[name] = value
        assert abs(sm.N(value - full[name].xreplace(subs), 30)) < 1e-25, name
    # each definition uses only earlier quantities
    order = list(defs)
    for k, (name, expr) in enumerate(defs.items()):
        used = {n for n, s in syms.items() if s in expr.free_symbols}
        assert used <= set(order[:k]), name


def test_matrices_in_quantities_match_the_benchmark_form():
    m = symbolic.matrices_in_quantities()
    s = symbolic.quantity_symbols()
    assert m["M"][0, 0] == s["ITxx"]
    assert m["K0"][0, 1] == -s["SA"]
    assert sm.expand(m["C1"][1, 0] + m["C1"][0, 1]) == sm.expand(
        s["ITxz"] / symbolic.parameter_symbols().w * sm.cos(symbolic.parameter_symbols().lam)
        - s["mu"] * s["mT"] * s["zT"]
    )


def test_is_zero_trig_decides_identities_exactly():
    x, y = sm.symbols("x y")
    zeros = [
        sm.sin(x) ** 2 + sm.cos(x) ** 2 - 1,
        sm.sin(2 * x) - 2 * sm.sin(x) * sm.cos(x),
        sm.cos(x) ** 4 - sm.sin(x) ** 4 - sm.cos(2 * x),
        sm.tan(x) - sm.sin(x) / sm.cos(x),
        sm.sin(x + y) - sm.sin(x) * sm.cos(y) - sm.cos(x) * sm.sin(y),
        (sm.sin(x) ** 2 + sm.cos(x) ** 2) / (x + 1) - 1 / (x + 1),
        sm.Integer(0),
    ]
    assert all(symbolic.is_zero_trig(e) for e in zeros)
    nonzeros = [sm.Integer(3), sm.sin(x) - sm.sin(y), sm.sin(x) ** 2 - sm.cos(x) ** 2, x * sm.cos(x)]
    assert not any(symbolic.is_zero_trig(e) for e in nonzeros)
    with pytest.raises(ValueError, match="not a rational function"):
        symbolic.is_zero_trig(sm.sqrt(x) - 1)
    with pytest.raises(ValueError, match=r"sines or cosines of \[x/2\]"):
        symbolic.is_zero_trig(sm.sin(x / 2) * sm.cos(x / 2) - sm.sin(x) / 2)


@pytest.mark.slow  # a few seconds: make test runs it, make check does not
def test_is_zero_trig_on_the_benchmark_matrices():
    """Whole entries times sin^2 + cos^2 of the steer axis tilt are themselves; C1 is not symmetric."""
    m = symbolic.symbolic_matrices()
    lam = symbolic.parameter_symbols().lam
    one = sm.sin(lam) ** 2 + sm.cos(lam) ** 2
    for name in NAMES:
        entry = m[name][1, 1]
        assert symbolic.is_zero_trig(entry * one - entry), name
        assert not symbolic.is_zero_trig(entry * one - entry + lam), name
    assert not symbolic.is_zero_trig(m["C1"][0, 1] - m["C1"][1, 0])
