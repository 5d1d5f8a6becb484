"""The figures' words in the reader's language (bikelib.i18n): the plotting functions take a language.

The Portuguese edition's build sets ``BIKELIB_LANGUAGE=pt_BR``, so the same code cells draw
Portuguese figures; a plotting function's ``language`` overrides it. Every word the library
marks with ``_`` must be in its catalogue (tests/test_translation.py checks it with the prose).
"""

import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import bikelib  # noqa: E402
from bikelib import i18n  # noqa: E402
from bikelib.errors import ArgumentError, ArgumentTypeError  # noqa: E402
from bikelib.modes import track_modes  # noqa: E402
from bikelib.plotting import draw_bicycle, plot_eigenvalues_vs_speed, plot_manoeuvre  # noqa: E402
from bikelib.simulation import lane_change  # noqa: E402


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def test_the_language_comes_from_the_argument_then_the_environment(monkeypatch):
    monkeypatch.delenv(i18n.LANGUAGE_ENV, raising=False)
    assert i18n.language() == "en"
    monkeypatch.setenv(i18n.LANGUAGE_ENV, "pt_BR")
    assert i18n.language() == "pt_BR" and i18n.language("en") == "en"
    monkeypatch.setenv(i18n.LANGUAGE_ENV, "klingon")
    with pytest.raises(ArgumentError, match=r"^\$BIKELIB_LANGUAGE = 'klingon': must be one of 'en', 'pt_BR'"):
        i18n.language()
    with pytest.raises(ArgumentTypeError, match=r"^language = 3: must be a language name"):
        i18n.language(3)


def test_the_eigenvalue_figure_speaks_the_language_it_is_given():
    modes = track_modes(bikelib.benchmark(), np.linspace(0.0, 10.0, 41))
    stable = bikelib.stable_speed_range(bikelib.benchmark())
    en = plot_eigenvalues_vs_speed(modes, "real", stable, language="en")
    pt = plot_eigenvalues_vs_speed(modes, "real", stable, language="pt_BR")
    assert en.get_xlabel() == "speed v [m/s]" and pt.get_xlabel() == "velocidade v [m/s]"
    labels = pt.get_legend_handles_labels()[1]
    assert "autoestável" in labels and "weave" in labels  # the modes keep the field's names


def test_the_environment_sets_every_figure_of_the_portuguese_edition(monkeypatch):
    monkeypatch.setenv(i18n.LANGUAGE_ENV, "pt_BR")
    ax = draw_bicycle(bikelib.benchmark())
    assert ax.get_ylabel() == "altura [m]"
    assert ax.get_legend_handles_labels()[1] == ["eixo de direção", "guidão e garfo H", "quadro B"]
    t, x, u, _ = lane_change(bikelib.benchmark(), 5.0)
    axes = plot_manoeuvre(t, x, u, 5.0)
    assert [a.get_ylabel() for a in axes] == [
        "ângulo de inclinação [graus]",
        "ângulo de esterço [graus]",
        "torque de esterço [N m]",
        "y, para a direita [m]",
    ]


def test_no_english_word_is_left_in_a_portuguese_figure_of_the_library():
    """Every text of these figures in Portuguese differs from its English, but symbols and units."""
    same = {"Re(s) [1/s]", "Im(s) [rad/s]", "lateral [m]", "weave", "capsize", "caster", ""}
    p = bikelib.benchmark()
    for draw in (
        lambda lang: draw_bicycle(p, language=lang),
        lambda lang: plot_eigenvalues_vs_speed(track_modes(p, np.linspace(0.0, 10.0, 21)), language=lang),
    ):
        texts = {}
        for lang in ("en", "pt_BR"):
            ax = draw(lang)
            texts[lang] = [ax.get_xlabel(), ax.get_ylabel(), *ax.get_legend_handles_labels()[1]]
        left = [e for e, t in zip(texts["en"], texts["pt_BR"]) if e == t and e not in same]
        assert not left, left


def test_a_word_without_translation_shows_its_english_and_the_checker_finds_it(tmp_path, monkeypatch):
    """Positive control: a new marked word is in the English figure and is flagged by the catalogue check."""
    from tests.conftest import script

    translation = script("translation")
    assert i18n.translate("a word nobody translated", "pt_BR") == "a word nobody translated"
    package = tmp_path / "bikelib"
    package.mkdir()
    (package / "fig.py").write_text(
        'ax.set_title(_("a word nobody translated", language))\n', encoding="utf-8"
    )
    monkeypatch.setattr(translation, "ROOT", tmp_path)
    assert [m.msgid for m in translation.library_messages(package)] == ["a word nobody translated"]


def underscore_assignments(source: str) -> list[int]:
    """The lines where ``source`` binds the name ``_`` (an assignment, a loop, a ``with`` or an
    unpacking): in a module that imports ``translate as _``, each would shadow the translator."""
    import ast

    return sorted(
        node.lineno
        for node in ast.walk(ast.parse(source))
        if isinstance(node, ast.Name) and node.id == "_" and isinstance(node.ctx, ast.Store)
    )


def test_no_module_that_translates_binds_the_underscore():
    """``_`` is the translator in every module that imports it so (``fig, _ = ...`` would break the
    words after it); the detector sees a planted unpacking and a loop."""
    assert underscore_assignments("fig, _ = plt.subplots()\nfor _ in range(2):\n    pass\n") == [1, 2]
    package = Path(bikelib.__file__).parent
    users = []
    for path in sorted(package.rglob("*.py")):
        source = path.read_text(encoding="utf-8")
        if "translate as _" in source:
            users.append(path.relative_to(package).as_posix())
            assert underscore_assignments(source) == [], path
    assert {"exercises/__init__.py", "stable_speeds.py"} <= set(users) and len(users) >= 4, users


def test_exercise_feedback_and_printed_ranges_speak_the_library_language(monkeypatch):
    """The checker's feedback, its hint and a printed stable range, in Portuguese when asked; their
    numbers are the English ones."""
    import bikelib.exercises

    p = bikelib.benchmark()
    r = bikelib.stable_speed_range(p)
    monkeypatch.delenv(i18n.LANGUAGE_ENV, raising=False)
    right_en = str(bikelib.exercises.check("ex-normal-trail", p.c * np.cos(p.lam)))
    wrong_en = str(bikelib.exercises.check("ex-normal-trail", 0.0))
    range_en = f"{r}"
    monkeypatch.setenv(i18n.LANGUAGE_ENV, "pt_BR")
    right_pt = str(bikelib.exercises.check("ex-normal-trail", p.c * np.cos(p.lam)))
    wrong_pt = str(bikelib.exercises.check("ex-normal-trail", 0.0))
    assert right_en.startswith("Correct: ex-normal-trail = ") and right_pt.startswith(
        "Correto: ex-normal-trail = "
    )
    assert wrong_en.startswith("Not yet: ") and wrong_pt.startswith("Ainda não: ") and "Dica: " in wrong_pt
    hint_en, hint_pt = wrong_en.split("Hint: ")[1], wrong_pt.split("Dica: ")[1]
    assert hint_pt != hint_en
    assert f"{r}" != range_en
    assert f"{bikelib.StableSpeedRange(2.0, float('inf')):.1f}" == "acima de 2.0 m/s"
    for en, pt in (
        (right_en, right_pt),
        (wrong_en.split("Hint")[0], wrong_pt.split("Dica")[0]),
        (range_en, f"{r}"),
    ):
        assert re.findall(r"\d+(?:\.\d+)?", en) == re.findall(r"\d+(?:\.\d+)?", pt)
