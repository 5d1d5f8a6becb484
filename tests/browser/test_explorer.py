"""The explorer of chapter 8 and the model in the reader's browser, held to the Python library.

The site's ``_static/bikelib_model.js`` is printed at build time from the
SymPy expressions (``bikelib.javascript``, ``book/_ext/bikelib_js.py``);
``_static/bikelib.js`` solves it (``window.bikelib``). In headless Chromium,
on the built chapter page:

- ``bikelib.eigenvalues`` and ``bikelib.stableSpeedRange`` agree with
  :func:`bikelib.eigenvalues` and :func:`bikelib.stable_speed_range` to 1e-9
  (relative) on 200 random but physical bicycles (a fixed seed), at speeds
  that include 0.684 m/s, next to the benchmark's double root;
- a bicycle the library refuses is refused, naming the same parameter;
- the explorer redraws when a slider moves or a value is typed, its reset,
  presets and switch give the library's stable ranges, it fits a phone and a
  desktop, and nothing is fetched from outside the site.

The update time of the explorer is a benchmark, not a test:
``benchmarks/bench_explorer.py``.
"""

from __future__ import annotations

import math
import subprocess

import numpy as np
import pytest

import bikelib
from bikelib.errors import ModelRangeError, NotPhysicalError
from bikelib.geometry import bicycle_geometry
from bikelib.modes import track_modes
from bikelib.parameters import PARAMETER_NAMES, PHYSICAL_RULES
from bikelib.stable_speeds import stable_speed_range
from tests.browser.conftest import ROOT
from tests.reference import V_CAPSIZE_PUB, V_WEAVE_PUB

PAGE = "notebooks/08_design_and_explorer.html"
#: Speeds of the comparison [m/s]: a grid, 0.684 m/s (the benchmark's two real roots meet at
#: 0.68428 m/s), the weave and capsize speeds of the benchmark, and fast ones.
SPEEDS = sorted({*np.linspace(0.0, 10.0, 41).tolist(), 0.684, 0.6843, V_WEAVE_PUB, V_CAPSIZE_PUB, 15.0, 40.0})
TOLERANCE = 1e-9
N_BICYCLES = 200


def random_bicycles(n: int = N_BICYCLES, seed: int = 15) -> list[bikelib.BenchmarkParameters]:
    """The benchmark, each body and dimension scaled at random, kept only if physical (deterministic).

    Each body's inertia tensor is scaled as a whole (so it stays positive
    definite within the triangle inequality); masses, lengths, trail and tilt
    vary independently.
    """
    rng = np.random.default_rng(seed)
    b = bikelib.benchmark().to_dict()
    out: list[bikelib.BenchmarkParameters] = []
    while len(out) < n:
        s = lambda lo, hi: float(rng.uniform(lo, hi))  # noqa: E731
        length = s(0.8, 1.25)
        d = dict(b)
        d["w"] = b["w"] * length
        d["c"] = s(-0.03, 0.2)
        d["lam"] = s(-0.1, 0.7)
        d["g"] = b["g"] * s(0.9, 1.1)
        for body in "RBHF":
            f = s(0.3, 3.0)
            for k in ("xx", "yy", "zz", "xz"):
                if f"I{body}{k}" in d:
                    d[f"I{body}{k}"] = b[f"I{body}{k}"] * f
            d[f"m{body}"] = b[f"m{body}"] * s(0.4, 2.5)
        for r in ("rR", "rF"):
            d[r] = b[r] * s(0.7, 1.3)
        d["xB"], d["zB"] = b["xB"] * s(0.5, 1.5) * length, b["zB"] * s(0.5, 1.5)
        d["xH"], d["zH"] = b["xH"] * length * s(0.95, 1.05), b["zH"] * s(0.7, 1.3)
        d["IBxz"] = b["IBxz"] * d["IBxx"] / b["IBxx"] * s(-1.0, 1.0)
        try:
            out.append(bikelib.BenchmarkParameters(**d))
        except ValueError:
            continue
    return out


@pytest.fixture(scope="module")
def page(site, site_url, browser_context):
    """The chapter page, loaded offline; ``page.external`` lists what it tried to fetch from outside."""
    page = browser_context.new_page()
    page.external = []
    page.errors = []

    def offline(route):
        url = route.request.url
        if url.startswith(site_url) or url.startswith("data:"):
            route.continue_()
        else:
            page.external.append(url)
            route.abort()

    page.route("**/*", offline)
    page.on("pageerror", lambda e: page.errors.append(str(e)))
    page.on("console", lambda m: m.type == "error" and page.errors.append(m.text))
    page.set_viewport_size({"width": 1280, "height": 900})
    page.goto(site_url + PAGE, wait_until="load")
    page.wait_for_function("window.bikelib && document.querySelector('#bx-result')?.textContent")
    yield page
    page.close()


def js_eigenvalues(page, bikes, speeds) -> np.ndarray:
    """``bikelib.eigenvalues`` of every bicycle, in one call: complex, ``(bicycles, speeds, 4)``."""
    raw = page.evaluate(
        "([ps, v]) => ps.map((p) => bikelib.eigenvalues(p, v))", [[b.to_dict() for b in bikes], speeds]
    )
    arr = np.array(raw, dtype=float)
    return arr[..., 0] + 1j * arr[..., 1]


def test_the_model_is_generated_at_build_time_not_committed(site):
    model = site / "_static" / "bikelib_model.js"
    text = model.read_text(encoding="utf-8")
    assert "GENERATED at build time by bikelib.javascript" in text
    assert "const M_00 = " in text and "const h_42 = " in text
    tracked = subprocess.run(
        ["git", "ls-files", "--", "*bikelib_model.js"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout
    assert not tracked.strip(), f"the generated model is committed: {tracked}"
    assert not (ROOT / "book" / "_static" / "bikelib_model.js").exists()


def test_only_the_explorer_page_loads_the_scripts(site):
    html = (site / PAGE).read_text(encoding="utf-8")
    for name in ("bikelib_model.js", "bikelib.js", "explorer.js", "explorer.css"):
        assert f"_static/{name}" in html, name
    assert "bikelib_model.js" not in (site / "notebooks" / "06_eigenvalues_vs_speed.html").read_text("utf-8")


def test_eigenvalues_agree_with_bikelib_on_200_bicycles(page):
    bikes = random_bicycles()
    got = js_eigenvalues(page, bikes, SPEEDS)
    worst = 0.0
    for bike, js in zip(bikes, got):
        ref = bikelib.eigenvalues(bike, SPEEDS)
        scale = np.abs(ref).max(axis=-1, keepdims=True)  # relative to the spectrum at each speed
        worst = max(worst, float((np.abs(js - ref) / scale).max()))
    print(f"largest relative difference of the eigenvalues: {worst:.2e}")
    assert worst < TOLERANCE


def test_eigenvalues_near_the_double_root_of_the_benchmark(page):
    """At 0.684 m/s the two real roots that become the weave are 0.048 1/s apart."""
    p = bikelib.benchmark()
    speeds = [0.68, 0.684, 0.6843, 0.685, 0.69]
    js = js_eigenvalues(page, [p], speeds)[0]
    ref = bikelib.eigenvalues(p, speeds)
    np.testing.assert_allclose(js, ref, rtol=TOLERANCE, atol=TOLERANCE * np.abs(ref).max())
    assert np.all(js[1].imag == 0) and np.all(js[-1][2:].imag != 0)  # real below, a complex pair above


def test_stable_speed_range_agrees_with_bikelib_on_200_bicycles(page):
    bikes = random_bicycles() + [
        bikelib.benchmark(),
        bikelib.benchmark().replace(c=-0.08),  # never self-stable
        bikelib.benchmark().replace(IRyy=0.0, IFyy=0.0),
    ]
    got = page.evaluate("(ps) => ps.map((p) => bikelib.stableSpeedRange(p))", [b.to_dict() for b in bikes])
    kinds = {"none": 0, "finite": 0, "infinite": 0}
    worst = 0.0
    for bike, js in zip(bikes, got):
        ref = stable_speed_range(bike)
        if ref is None:
            assert js is None, (bike, js)
            kinds["none"] += 1
            continue
        assert js is not None, (bike, ref)
        for a, b in zip(js, ref):
            if math.isinf(b):
                assert a is None or math.isinf(a), (a, b)  # JSON has no Infinity: null
                kinds["infinite"] += 1
            else:
                worst = max(worst, abs(a - b) / b)
        kinds["finite"] += 1
    print(f"largest relative difference of the stable speeds: {worst:.2e}; {kinds}")
    assert worst < TOLERANCE
    assert kinds["none"] > 0 and kinds["finite"] > 100  # the sample holds both kinds
    assert got[-3] == pytest.approx(list(stable_speed_range(bikelib.benchmark())), rel=1e-12)


def test_a_capsize_speed_of_infinity_is_infinity(page):
    """Where the library says v_capsize = inf, JavaScript says Infinity (JSON would show null)."""
    candidates = [b for b in random_bicycles() if (r := stable_speed_range(b)) and math.isinf(r.v_capsize)]
    if not candidates:
        pytest.skip("no bicycle of the sample stays stable at every speed")
    flags = page.evaluate(
        "(ps) => ps.map((p) => bikelib.stableSpeedRange(p)[1] === Infinity)",
        [b.to_dict() for b in candidates],
    )
    assert all(flags)


def _bad_bicycles() -> list[tuple[str, dict]]:
    b = bikelib.benchmark().to_dict()
    return [
        ("mR", b | {"mR": -2.0}),
        ("w", b | {"w": 0.0}),
        ("mB", b | {"mB": -85.0}),
        ("lam", b | {"lam": 2.0}),
        ("zB", b | {"zB": 0.1}),
        ("zH", b | {"zH": 0.0}),
        ("IHxx", b | {"IHxx": -1.0}),
        ("IBxz", b | {"IBxz": 10.0}),
        ("IRyy", b | {"IRyy": 0.2}),  # a wheel's principal moments break the triangle inequality
        ("IBxx", b | {"IBxx": 20.0}),  # so do the rear frame's
        ("rF", b | {"rF": 0.0}),  # a skate that spins
        ("mB", b | {"mB": 1e300}),  # physical, but beyond floating point
    ]


def python_refusal(values: dict) -> tuple[str, str] | None:
    """``(parameter, rule)`` of the library's refusal of a bicycle (``("p", "model_range")`` for one
    beyond floating point), or None if it is accepted."""
    try:
        bikelib.stable_speed_range(bikelib.BenchmarkParameters(**values))
    except NotPhysicalError as error:
        return error.parameter, error.rule
    except ModelRangeError:
        return "p", "model_range"
    return None


JS_REFUSALS = """(ps) => ps.map((p) => [() => bikelib.eigenvalues(p, [1]), () => bikelib.stableSpeedRange(p),
    () => bikelib.view(p, [0, 1])]
  .map((f) => { try { f(); return null; } catch (e) { return [e.parameter, e.rule, e.message]; } }))"""


def broken_bicycles(n: int = N_BICYCLES, seed: int = 7) -> list[dict]:
    """``n`` bicycles of :func:`random_bicycles`, each with one parameter (or two, for a skate or a
    massless wheel that spins) set to break a rule, or to leave floating point."""
    rng = np.random.default_rng(seed)
    breaks = [
        lambda d: d | {str(rng.choice(["w", "g", "mB", "mH"])): -float(rng.uniform(0, 2))},
        lambda d: d | {str(rng.choice(["rR", "rF", "mR", "mF"])): -float(rng.uniform(0.01, 1))},
        lambda d: d | {"lam": float(rng.choice([-1, 1]) * rng.uniform(np.pi / 2, 4))},
        lambda d: d | {str(rng.choice(["zB", "zH"])): float(rng.uniform(0, 1))},
        lambda d: d | {str(rng.choice(["rR", "rF"])): 0.0},  # a skate that spins
        lambda d: d | {str(rng.choice(["mR", "mF"])): 0.0},  # a massless wheel with inertia
        lambda d: d | {str(rng.choice(["IBxx", "IByy", "IHzz", "IFxx"])): -float(rng.uniform(0.1, 5))},
        lambda d: d | {"IBxz": float(rng.choice([-1, 1])) * 2 * float(np.sqrt(d["IBxx"] * d["IBzz"]))},
        lambda d: d | {"IRyy": 3.0 * d["IRxx"]},  # a wheel beyond the triangle inequality
        lambda d: d | {"IHxx": 5.0 * (d["IHyy"] + d["IHzz"])},
        lambda d: d | {str(rng.choice(PARAMETER_NAMES)): float(rng.choice([np.nan, np.inf, -np.inf]))},
        lambda d: d | {"mB": 1e300},  # physical, but beyond floating point
    ]
    return [breaks[k % len(breaks)](b.to_dict()) for k, b in enumerate(random_bicycles(n, seed))]


def test_the_browser_refuses_what_the_library_refuses_by_parameter_and_rule(page):
    """On 200 broken bicycles (every rule of PHYSICAL_RULES, and floating point), the JavaScript
    names the parameter and the rule that the library's NotPhysicalError names."""
    bikes = broken_bicycles() + [values for _, values in _bad_bicycles()]
    got = page.evaluate(JS_REFUSALS, bikes)
    rules = set()
    for values, verdicts in zip(bikes, got):
        python = python_refusal(values)
        assert python is not None, values
        rules.add(python[1])
        for verdict in verdicts:
            assert verdict is not None, (
                f"accepted by the browser, refused by the library as {python}: {values}"
            )
            assert tuple(verdict[:2]) == python, (verdict, python)
            assert verdict[0] in verdict[2], verdict  # the message names what it refuses
    assert rules == set(PHYSICAL_RULES) | {"model_range"}, "every rule is exercised"


def test_the_geometry_is_the_librarys_on_200_bicycles(page):
    bikes = random_bicycles()
    got = page.evaluate("(ps) => ps.map((p) => bikelib.geometry(p))", [b.to_dict() for b in bikes])
    for b, js in zip(bikes, got):
        want = bicycle_geometry(b)
        assert set(js) == set(want)
        for name, point in want.items():
            np.testing.assert_allclose(js[name], point, rtol=1e-12, atol=1e-12, err_msg=name)


def test_the_modes_are_tracked_as_in_the_library_on_200_bicycles(page):
    """trackModes follows and names the weave, capsize and caster as bikelib.modes.track_modes does.

    Every speed has the library's four eigenvalues. The names are compared on every bicycle whose
    capsize and caster stay real: where they too form a complex pair (some bicycles, at low or high
    speed), which real root continues which branch where a pair forms or splits is a tie that
    round-off breaks, in either implementation."""
    bikes = random_bicycles()
    speeds = np.linspace(0.0, 10.0, 101)
    got = page.evaluate(
        "([ps, v]) => ps.map((p) => bikelib.trackModes(p, v))",
        [[b.to_dict() for b in bikes], speeds.tolist()],
    )
    named = 0
    for b, js in zip(bikes, got):
        tracked = track_modes(b, speeds)
        theirs = {
            k: np.array(js[k], dtype=float) @ np.array([1.0, 1j]) for k in ("weave", "capsize", "caster")
        }
        ours = {k: tracked.mode(k) for k in theirs}
        tol = 1e-8 * (1.0 + np.abs(tracked.eigenvalues))
        every = np.concatenate(
            [theirs["weave"], theirs["capsize"][:, None], theirs["caster"][:, None]], axis=1
        )
        assert np.all(np.abs(np.sort_complex(every) - np.sort_complex(tracked.eigenvalues)) <= tol), b
        if np.any(ours["capsize"].imag != 0) or np.any(ours["caster"].imag != 0):
            continue
        named += 1
        for k in theirs:
            assert np.all(np.abs(theirs[k] - ours[k]) <= 1e-8 * (1.0 + np.abs(ours[k]))), (k, b)
    assert named >= 0.75 * len(bikes), f"the names are compared on {named} bicycles only"


def test_the_explorers_view_is_the_three_answers_from_one_check(page):
    """bikelib.view, which the explorer draws from, checks the bicycle once and gives exactly what
    trackModes, stableSpeedRange and geometry give apart (its refusals are compared with the
    library's in the refusal test above)."""
    bikes = [b.to_dict() for b in random_bicycles(50, seed=11)]
    views, apart = page.evaluate(
        """([ps, v]) => [ps.map((p) => bikelib.view(p, v)),
            ps.map((p) => ({modes: bikelib.trackModes(p, v), stable: bikelib.stableSpeedRange(p),
                            geometry: bikelib.geometry(p)}))]""",
        [bikes, np.linspace(0.0, 10.0, 21).tolist()],
    )
    assert views == apart
    assert sum(v["stable"] is not None for v in views) >= 10, "some of the bicycles are self-stable"


def test_names_types_and_speeds_are_checked(page):
    b = bikelib.benchmark().to_dict()
    messages = page.evaluate(
        """(b) => [
          () => { const p = {...b, mb: 85}; delete p.mB; return bikelib.eigenvalues(p, [1]); },
          () => bikelib.eigenvalues({...b, mB: "85"}, [1]),
          () => bikelib.eigenvalues({...b, mB: true}, [1]),
          () => bikelib.eigenvalues(b, [0, 2000]),
          () => bikelib.eigenvalues(b, [0, NaN]),
        ].map((f) => { try { f(); return null; } catch (e) { return e.message; } })""",
        b,
    )
    assert messages[0] == "unknown parameter(s) 'mb' (did you mean 'mB'?); missing parameter(s) 'mB'"
    assert messages[1].startswith('mB = "85": must be a real number')
    assert messages[2] == "mB = true: must be a real number, not bool"
    assert messages[3].startswith("speeds[1] = 2000: speeds must lie within +-1000")
    assert messages[4] == "speeds[1] = NaN: must be finite"


def test_hostile_input_is_refused_by_name_and_read_once(page):
    """Issue 23: a sweep too long for the main thread, ``__proto__`` keys, BigInts, getters.

    Each case was handled wrongly once: a sweep of 1e6 speeds blocked the page for 47 s,
    ``__proto__`` gave "did you mean '[object Object]'", a BigInt failed in the message's
    own formatting, and a getter's second value reached the model unchecked.
    """
    from bikelib.javascript import MAX_BROWSER_SPEEDS

    b = bikelib.benchmark().to_dict()
    out = page.evaluate(
        """([b, limit]) => {
          const caught = (f) => { try { f(); return null; } catch (e) { return [e.message, e.rule || null]; } };
          const started = performance.now();
          const tooMany = caught(() => bikelib.eigenvalues(b, new Float64Array(10000000)));
          const refusedIn = performance.now() - started;
          const proto = JSON.parse('{"__proto__": 1, ' + JSON.stringify(b).slice(1));
          const reads = {};
          const getters = {};
          for (const [k, v] of Object.entries(b)) {
            Object.defineProperty(getters, k, {
              enumerable: true,
              get() { reads[k] = (reads[k] || 0) + 1; return k === "mB" && reads[k] > 1 ? -5 : v; },
            });
          }
          return {
            tooMany, refusedIn,
            atLimit: bikelib.eigenvalues(b, new Float64Array(limit)).length,
            proto: caught(() => bikelib.eigenvalues(proto, [1])),
            bigint: caught(() => bikelib.eigenvalues({...b, mB: 85n}, [1])),
            bigSpeed: caught(() => bikelib.eigenvalues(b, [5n])),
            fromGetters: bikelib.eigenvalues(getters, [5]),
            plain: bikelib.eigenvalues(b, [5]),
            reads,
          };
        }""",
        [b, MAX_BROWSER_SPEEDS],
    )
    assert out["tooMany"] == [
        f"speeds has 10000000 speeds: at most {MAX_BROWSER_SPEEDS} in the browser, whose main thread they "
        "would block; the library (bikelib.eigenvalues in Python) takes up to 10000000",
        "max_speeds",
    ]
    assert out["refusedIn"] < 50, "refused before any speed is read"
    assert out["atLimit"] == MAX_BROWSER_SPEEDS
    assert out["proto"] == ["unknown parameter(s) '__proto__'", None]
    assert out["bigint"] == ["mB = 85n: must be a real number, not bigint", None]
    assert out["bigSpeed"] == ["speeds[0] = 5n: must be a real number [m/s], not bigint", None]
    assert out["fromGetters"] == out["plain"], "the value checked is the value computed with"
    assert set(out["reads"].values()) == {1} and len(out["reads"]) == 26, "each parameter read once"


def test_a_steer_axis_near_horizontal_stays_on_the_drawing(page):
    """Was: lam = 1.5707963 put the axis top at x = -3.4e7 m (the axis' length went as 1 / cos lam)."""
    p = bikelib.benchmark().replace(lam=1.5707963)
    js = page.evaluate("(p) => bikelib.geometry(p)", p.to_dict())
    want = bicycle_geometry(p)
    np.testing.assert_allclose(js["axis_top"], want["axis_top"], rtol=1e-12)
    reach = math.dist(want["axis_top"], want["axis_ground"])
    assert reach == pytest.approx(1.3 * 0.7 / 0.25), "1.3 times the fork's height over cos 75.5 degrees"
    assert reach == pytest.approx(
        math.dist(
            *(bicycle_geometry(bikelib.benchmark().replace(lam=1.4))[k] for k in ("axis_top", "axis_ground"))
        )
    ), "bounded the same way from 75 degrees on"


def test_the_triangle_rule_is_waived_knowingly_as_in_the_library(page):
    import yaml

    from bikelib.io import from_bicycleparameters

    path = ROOT / "tests" / "fixtures" / "bicycleparameters" / "benchmark-realizedopttwo.yml"
    values = {k: v for k, v in yaml.safe_load(path.read_text()).items() if k != "v"}
    out = page.evaluate(
        """(p) => { const caught = (f) => { try { return f(); } catch (e) { return e.rule; } };
          return [caught(() => bikelib.stableSpeedRange(p)),
                  bikelib.stableSpeedRange(p, {triangleTolerance: Infinity}),
                  caught(() => bikelib.stableSpeedRange(p, {triangleTolerance: NaN}))]; }""",
        values,
    )
    want = stable_speed_range(from_bicycleparameters(path, triangle_tolerance=math.inf))
    assert out[0] == "triangle" and out[2] is None
    np.testing.assert_allclose(out[1][0], want.v_weave, rtol=1e-9)
    assert out[1][1] == want.v_capsize or math.isclose(out[1][1], want.v_capsize, rel_tol=1e-9)


def test_the_two_mass_skate_works_as_in_the_library(page):
    skate = getattr(bikelib.parameters, "two_mass_skate", None)
    if skate is None:
        pytest.skip("bikelib.parameters has no two_mass_skate")
    p = skate()
    js = js_eigenvalues(page, [p], [0.5, 3.0, 8.0])[0]
    ref = bikelib.eigenvalues(p, [0.5, 3.0, 8.0])
    np.testing.assert_allclose(js, ref, rtol=TOLERANCE, atol=TOLERANCE * np.abs(ref).max())


# -- the explorer -----------------------------------------------------------------------------


def state(page) -> dict:
    """What the explorer shows: its sentence, its curves, its bicycle, and the count of redraws."""
    return page.evaluate(
        """() => ({
          result: document.querySelector('#bx-result').textContent,
          vWeave: document.querySelector('#bx-result').dataset.vWeave,
          vCapsize: document.querySelector('#bx-result').dataset.vCapsize,
          weave: document.querySelector('#bx-real polyline').getAttribute('points'),
          band: document.querySelector('#bx-real .bx-band').getAttribute('width'),
          front: document.querySelector('#bx-bicycle .bx-wheel:nth-of-type(2)').getAttribute('cx'),
          side: document.querySelector('#bx-bicycle desc').textContent,
          updates: Number(document.querySelector('[data-bikelib-explorer]').dataset.updates),
          error: document.querySelector('#bx-error').hidden ? null : document.querySelector('#bx-error').textContent,
        })"""
    )


def expected_sentence(p: bikelib.BenchmarkParameters) -> str:
    r = stable_speed_range(p)
    return f"from v_weave = {r.v_weave:.4f} m/s to v_capsize = {r.v_capsize:.4f} m/s"


def reset(page) -> None:
    page.click("#bx-reset")


def test_the_explorer_shows_the_benchmark_on_arrival(page):
    s = state(page)
    assert expected_sentence(bikelib.benchmark()) in s["result"]
    assert "4.2924" in s["result"] and "6.0243" in s["result"]
    assert float(s["band"]) > 0 and s["error"] is None
    assert not page.errors, page.errors


def test_moving_a_slider_redraws_everything(page):
    reset(page)
    before = state(page)
    page.fill("#bx-w", "1.1")  # the wheelbase slider
    after = state(page)
    assert after["updates"] > before["updates"]
    assert page.input_value("#bx-w-number") == "1.1"
    for key in ("result", "weave", "band", "front", "side"):
        assert after[key] != before[key], key
    assert expected_sentence(bikelib.benchmark().replace(w=1.1)) in after["result"]


@pytest.mark.parametrize(
    ("control", "value", "change"),
    [
        ("mB", "120", {"mB": 120.0}),
        ("c", "0.1", {"c": 0.1}),
        ("lam", "20", {"lam": math.radians(20.0)}),
        ("hB", "1.1", {"zB": -1.1}),
        ("IRyy", "0.05", {"IRyy": 0.05}),
        ("IFyy", "0.1", {"IFyy": 0.1}),
    ],
)
def test_every_slider_and_its_number_give_the_library_range(page, control, value, change):
    p = bikelib.benchmark().replace(**change)
    for element in (f"#bx-{control}", f"#bx-{control}-number"):
        reset(page)
        page.fill(element, value)
        assert expected_sentence(p) in state(page)["result"], element


def test_the_thesis_masses_and_reset(page):
    for mass in (50, 85, 180):
        page.click(f"button[data-mass='{mass}']")
        s = state(page)
        assert expected_sentence(bikelib.benchmark().replace(mB=float(mass))) in s["result"]
        assert page.input_value("#bx-mB-number") == str(mass)
        assert "Table 2" in s["result"]
    page.fill("#bx-c", "0.2")
    page.fill("#bx-w", "0.8")
    reset(page)
    s = state(page)
    assert expected_sentence(bikelib.benchmark()) in s["result"]
    assert page.input_value("#bx-c-number") == "0.08" and page.input_value("#bx-w-number") == "1.02"


def test_the_spin_switch_takes_the_wheels_spin_away(page):
    reset(page)
    page.uncheck("#bx-spin")
    s = state(page)
    no_spin = bikelib.benchmark().replace(IRyy=0.0, IFyy=0.0)
    r = stable_speed_range(no_spin)
    if r is None:
        assert "Never self-stable" in s["result"]
    else:
        assert f"{r.v_weave:.4f}" in s["result"]
    assert page.is_disabled("#bx-IRyy") and page.input_value("#bx-IFyy-number") == "0"
    page.check("#bx-spin")
    assert expected_sentence(bikelib.benchmark()) in state(page)["result"]
    assert page.input_value("#bx-IRyy-number") == "0.12"


def test_a_typed_bicycle_that_is_not_physical_is_refused_with_its_rule(page):
    reset(page)
    page.fill("#bx-hB-number", "-0.2")  # the rear frame below the ground
    s = state(page)
    assert s["error"] and "zB = 0.2 [m]" in s["error"] and "above the ground" in s["error"]
    page.fill("#bx-hB-number", "0.9")
    s = state(page)
    assert s["error"] is None and expected_sentence(bikelib.benchmark()) in s["result"]


def test_a_never_stable_bicycle_says_so(page):
    reset(page)
    page.fill("#bx-c-number", "-0.04")
    s = state(page)
    assert stable_speed_range(bikelib.benchmark().replace(c=-0.04)) is None
    assert "Never self-stable" in s["result"] and float(s["band"]) == 0


def test_the_explorer_is_labelled_for_assistive_technology(page):
    missing = page.evaluate(
        """() => {
          const root = document.querySelector('[data-bikelib-explorer]');
          const bad = [];
          for (const input of root.querySelectorAll('input')) {
            const named = input.labels.length || input.getAttribute('aria-labelledby') || input.getAttribute('aria-label');
            if (!named) bad.push(input.id);
          }
          for (const svg of root.querySelectorAll('.bx-plot svg, .bx-side svg')) {
            if (svg.getAttribute('role') !== 'img' || !svg.querySelector('title') || !svg.querySelector('desc').textContent)
              bad.push(svg.id);
          }
          return bad;
        }"""
    )
    assert not missing


@pytest.mark.parametrize("width", [390, 1280])
def test_the_explorer_fits_the_screen(page, width):
    page.set_viewport_size({"width": width, "height": 900})
    # measure the layout once it has settled at the new width (the theme moves its columns)
    page.evaluate("() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done)))")
    page.wait_for_timeout(500)
    try:
        m = page.evaluate(
            """() => {
              const root = document.querySelector('[data-bikelib-explorer]');
              const box = (e) => e.getBoundingClientRect();
              const rows = [...root.querySelectorAll('.bx-row, .bx-buttons, .bx-plot, .bx-side')].map(box);
              const overlaps = [];
              rows.forEach((a, i) => rows.slice(i + 1).forEach((b, j) => {
                if (a.left < b.right - 1 && b.left < a.right - 1 && a.top < b.bottom - 1 && b.top < a.bottom - 1)
                  overlaps.push([i, i + 1 + j]);
              }));
              const r = box(root);
              return {pageWidth: document.documentElement.scrollWidth, viewport: window.innerWidth,
                      left: r.left, right: r.right, overlaps,
                      plots: [...root.querySelectorAll('.bx-plot')].map((e) => box(e).width),
                      tick: Math.min(...[...root.querySelectorAll('.bx-tick')].map((t) => box(t).height))};
            }"""
        )
    finally:
        page.set_viewport_size({"width": 1280, "height": 900})
    assert m["pageWidth"] <= m["viewport"], m
    assert m["left"] >= 0 and m["right"] <= m["viewport"], m
    assert not m["overlaps"], m
    assert min(m["plots"]) >= 300, m  # each plot wide enough to read
    assert m["tick"] >= 9, m  # tick labels of at least 9 px


def test_nothing_is_fetched_from_outside(page):
    assert not page.external, page.external
    assert not page.errors, page.errors


def test_the_compact_explorer_of_the_balance_chapter(site_url, browser_context):
    """Why a bicycle balances: trail, tilt and the spin switch only, and the same numbers."""
    page = browser_context.new_page()
    try:
        page.goto(site_url + "notebooks/09_why_it_balances.html", wait_until="load")
        page.wait_for_function("window.bikelib && document.querySelector('#bx-result')?.textContent")
        sliders = page.eval_on_selector_all("input[type=range]", "els => els.map(e => e.dataset.key)")
        assert sliders == ["c", "lam"]
        assert page.locator(".bx-preset").count() == 0 and page.locator("#bx-imag").count() == 0
        assert expected_sentence(bikelib.benchmark()) in state(page)["result"]
        page.uncheck("#bx-spin")
        assert stable_speed_range(bikelib.benchmark().replace(IRyy=0.0, IFyy=0.0)) is None
        assert "Never self-stable" in state(page)["result"]
        page.check("#bx-spin")
        page.fill("#bx-c-number", "0")
        assert expected_sentence(bikelib.benchmark().replace(c=0.0)) in state(page)["result"]
    finally:
        page.close()


#: What the drawing's labels must keep clear of: every drawn part but the texts themselves.
COLLISIONS = """() => {
  const svg = document.querySelector('#bx-bicycle');
  const labels = [...svg.querySelectorAll('.bx-label-text')].filter((t) => t.textContent.trim());
  const boxes = labels.map((t) => { const r = t.getBoundingClientRect();
    return {name: t.dataset.label, l: r.left + 1, r: r.right - 1, t: r.top + 1, b: r.bottom - 1}; });
  const frame = svg.getBoundingClientRect();
  const problems = [];
  for (const b of boxes) {
    if (b.l < frame.left - 1 || b.r > frame.right + 1 || b.t < frame.top - 1 || b.b > frame.bottom + 1)
      problems.push(`${b.name} leaves the drawing`);
  }
  boxes.forEach((a, i) => boxes.slice(i + 1).forEach((b) => {
    if (a.l < b.r && b.l < a.r && a.t < b.b && b.t < a.b) problems.push(`${a.name} on ${b.name}`);
  }));
  for (const shape of svg.querySelectorAll('line, polyline, circle, path:not(marker path)')) {
    if (shape.closest('marker, defs')) continue;
    const m = shape.getScreenCTM();
    const n = shape.getTotalLength();
    if (!m || !(n > 0)) continue;
    const kind = shape.getAttribute('class') || shape.tagName;
    for (let k = 0; k <= 240; k++) {
      const q = shape.getPointAtLength((n * k) / 240).matrixTransform(m);
      for (const b of boxes)
        if (q.x > b.l && q.x < b.r && q.y > b.t && q.y < b.b) problems.push(`${b.name} on ${kind}`);
    }
  }
  return [...new Set(problems)];
}"""


def control_extremes() -> list[tuple[str, float]]:
    """Each slider of the library's table at the two ends of its range."""
    from bikelib.explorer import CONTROLS

    return [(c.key, x) for c in CONTROLS for x in (c.minimum, c.maximum)]


@pytest.mark.parametrize(("key", "value"), [("benchmark", None), *control_extremes()])
def test_the_drawing_s_labels_collide_with_nothing(page, key, value):
    """At the benchmark and at both ends of every slider: no label on another or on a line."""
    reset(page)
    if value is not None:
        page.fill(f"#bx-{key}-number", repr(value))
    problems = page.evaluate(COLLISIONS)
    assert not problems, f"{key} = {value}: {problems}"


def test_the_detector_of_collisions_sees_a_planted_one(page):
    """Positive control: a label moved onto the front wheel is found."""
    reset(page)
    page.evaluate(
        """() => { const t = document.querySelector('#bx-bicycle [data-label="w"]');
                   const hub = document.querySelectorAll('#bx-bicycle .bx-wheel')[1];
                   t.setAttribute('x', hub.getAttribute('cx'));
                   t.setAttribute('y', String(Number(hub.getAttribute('cy')) - Number(hub.getAttribute('r')))); }"""
    )
    problems = page.evaluate(COLLISIONS)
    reset(page)
    assert any(p.startswith("w on") for p in problems), problems


def test_the_plots_label_the_units_of_the_chapter_figures(page):
    labels = page.eval_on_selector_all(".bx-plot .bx-label", "els => els.map((e) => e.textContent)")
    assert "Re(s) [1/s]" in labels and "Im(s) [rad/s]" in labels, labels


def test_the_explorer_works_on_a_phone(page):
    """390 x 844: the real parts stay on screen while the sliders scroll under them, every control
    is at least 44 px high, and nothing covers the sliders."""
    page.set_viewport_size({"width": 390, "height": 844})
    try:
        page.evaluate("() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done)))")
        page.wait_for_timeout(500)
        m = page.evaluate(
            """async () => {
              const root = document.querySelector('[data-bikelib-explorer]');
              const seen = [];
              root.scrollIntoView({block: 'start'});
              for (const row of [...root.querySelectorAll('.bx-row')].filter((r) => r.querySelector('input[type=range]'))) {
                // scroll the row to just below what stays on screen (the sticky view)
                const view = root.querySelector('.bx-view').getBoundingClientRect();
                window.scrollBy(0, row.getBoundingClientRect().top - Math.max(view.bottom, 0) - 8);
                await new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done)));
                const plot = root.querySelector('#bx-real').getBoundingClientRect();
                const slider = row.querySelector('input[type=range]').getBoundingClientRect();
                const label = row.querySelector('label').getBoundingClientRect();
                const onTop = document.elementFromPoint(label.left + 5, label.top + label.height / 2);
                seen.push({key: row.querySelector('input').dataset.key,
                           plotTop: plot.top, plotBottom: plot.bottom, sliderTop: slider.top,
                           sliderBottom: slider.bottom, covered: !(onTop && row.contains(onTop))});
              }
              const h = (sel) => [...root.querySelectorAll(sel)].map((e) => [e.id || e.textContent, e.getBoundingClientRect().height]);
              return {seen, viewport: innerHeight,
                      small: [...h('input[type=range]'), ...h('input[type=number]'), ...h('button'),
                              ...h('.bx-switch label')].filter(([, height]) => height < 44),
                      box: root.querySelector('#bx-spin').getBoundingClientRect().height};
            }"""
        )
    finally:
        page.set_viewport_size({"width": 1280, "height": 900})
    for s in m["seen"]:
        assert 0 <= s["plotTop"] and s["plotBottom"] <= m["viewport"], f"the plot is off screen at {s}"
        assert s["plotBottom"] <= s["sliderTop"] and s["sliderBottom"] <= m["viewport"], s
        assert not s["covered"], f"something covers the label of {s['key']}"
    assert not m["small"], f"touch targets under 44 px: {m['small']}"
    assert m["box"] >= 24, m
