"""Every chapter notebook run in a real JupyterLab, as a reader runs it.

A JupyterLab server (this environment's, with jupyterlab-myst) serves a copy
of ``notebooks/`` (JupyterLab saves what it runs; the repository's notebooks
stay without outputs). Headless Chromium opens each notebook of ``_toc.yml``,
runs all cells from the Run menu and waits for the kernel, then the tests
assert what a reader sees:

- every figure of the notebook is an image output of its cell;
- no cell printed an error;
- no rendered markdown cell shows raw MyST ({eval}, {ref}, directive fences,
  ``:label:``...), and every {eval} expression showed a value;
- the only references that jupyterlab-myst marks as unresolved (a warning
  icon before the bare label) are citations, whose keys read as text;
  chapters, figures and equations are referred to in words that read in a
  notebook on its own;
- solutions are collapsed: the dropdown that opens a solution is closed and
  the solution's other cells are collapsed;
- what the site hides stays hidden (:data:`DETECTORS`): no ``{eval}`` shown
  as its source (the inline ``code`` of the rendered cell is read, not
  stripped), no hidden check's code or output, no solution's output, and
  every solution under its closed gate (``scripts/jupyterlab_cells.py``);
- exercises carry the site's numbers (``Exercise 2.1``).

Each detector is proved on a notebook planted with its defect
(:func:`test_the_detectors_see_planted_defects`).

A screenshot of each notebook's first screen goes to
``_build/screenshots/jupyterlab/``. Without Chromium the tests skip (and fail
under ``CI=true``).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from dataclasses import dataclass, field
from pathlib import Path

import nbformat
import pytest

from tests.browser.conftest import CHROMIUM_FLAGS, INSTALL_CHROMIUM, ROOT, chromium_path, skip_or_fail
from tests.conftest import EVAL, exercise_labels, expected_exercise_numbers, jupyterlab_cells, toc_notebooks

NOTEBOOKS = [Path(n).name + ".ipynb" for n in toc_notebooks()]
#: The Portuguese edition's notebooks (``make book`` writes them into ``_build/pt_BR/src``), as a
#: Portuguese student downloads them; two chapters, rich in the words their code writes.
PT_SOURCES = ROOT / "_build" / "pt_BR" / "src" / "notebooks"
PT_NOTEBOOKS = ["pt/06_eigenvalues_vs_speed.ipynb", "pt/11_controllers.ipynb"]
ALL_NOTEBOOKS = NOTEBOOKS + PT_NOTEBOOKS
BIB_KEYS = set(re.findall(r"@\w+\{([^,\s]+),", (ROOT / "book" / "references.bib").read_text()))
RUN_TIMEOUT_S = 300
#: Run All again if, this long after it, no visible code cell has started
RETRY_AFTER_S = 20

#: Text that must not survive rendering in a markdown cell.
RAW_MYST = re.compile(
    r"\{(eval|ref|numref|eq|glue|cite|py:\w+|term|doc)(:\w+)?\}`|```|:::"
    r"|^:(label|name|class):|\{(exercise|solution)[-\w]*\}|\$\$|\\begin\{",
    re.M,
)

#: JupyterLab settings for the test: every cell in the DOM (no windowing),
#: no news pop-up over the page.
LAB_SETTINGS = {
    "@jupyterlab/notebook-extension/tracker.jupyterlab-settings": {
        "windowingMode": "none",
        "autoStartDefaultKernel": True,
    },
    "@jupyterlab/apputils-extension/notification.jupyterlab-settings": {"fetchNews": "false"},
}

INSPECT = """() => {
  const cells = [...document.querySelectorAll('.jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook .jp-Cell')];
  return cells.map(c => {
    const md = c.classList.contains('jp-MarkdownCell');
    const rendered = c.querySelector('.jp-InputArea > .myst');
    let text = '', prose = '', codes = [], unresolved = [];
    if (md && rendered) {
      unresolved = [...rendered.querySelectorAll('.text-yellow-600')].map(e => e.innerText.trim());
      const copy = rendered.cloneNode(true);
      copy.querySelectorAll('pre, mjx-container, .MathJax, math').forEach(e => e.remove());
      text = copy.innerText;
      // inline code, kept apart: an {eval} whose value never came shows as its source in <code>
      codes = [...copy.querySelectorAll('code')].map(e => e.textContent);
      copy.querySelectorAll('code').forEach(e => e.remove());
      prose = copy.innerText;
    }
    return {
      markdown: md,
      text,
      prose,
      codes,
      // a cell under a collapsed heading (a solution's gate) is not on the page at all
      visible: c.offsetHeight > 0,
      // what a reader sees of the cell's input and outputs (a collapsed part is a placeholder)
      // a collapsed input shows its first line: only a comment may show there
      placeholder: c.offsetHeight > 0 ? (c.querySelector('.jp-InputPlaceholder')?.innerText || '') : '',
      inputShown: c.offsetHeight > 0 && !c.querySelector('.jp-InputPlaceholder')
        && [...c.querySelectorAll('.jp-InputArea')].some(e => e.offsetHeight > 0),
      outputsShown: [...c.querySelectorAll('.jp-OutputArea-output')]
        .filter(o => o.offsetHeight > 0).map(o => o.innerText.slice(0, 200)),
      unresolved,
      collapsed: !!c.querySelector('.jp-InputPlaceholder'),
      openDetails: c.querySelectorAll('details[open]').length,
      details: c.querySelectorAll('details').length,
      tables: c.querySelectorAll('.jp-OutputArea-output table').length,
      images: c.querySelectorAll('.jp-OutputArea-output img, .jp-OutputArea-output svg, .jp-RenderedSVG, .jp-RenderedImage').length,
      errors: [...c.querySelectorAll('.jp-OutputArea-output')]
        .filter(o => o.dataset.mimeType === 'application/vnd.jupyter.stderr' || o.querySelector('.jp-RenderedText[data-mime-type="application/vnd.jupyter.stderr"]'))
        .map(o => o.innerText).filter(t => /Error|Traceback/.test(t)),
      // textContent: a collapsed cell's prompt is hidden but still there
      busy: [...c.querySelectorAll('.jp-InputPrompt')].some(e => e.textContent.includes('*')),
      // a collapsed cell shows no prompt: it counts as run once the kernel is quiet
      prompted: [...c.querySelectorAll('.jp-InputPrompt')].some(e => /\\[(\\d+|\\*)\\]/.test(e.textContent)),
      executed: md || !c.querySelector('.jp-InputArea-prompt')
                || [...c.querySelectorAll('.jp-InputPrompt')].some(e => /\\[\\d+\\]/.test(e.textContent)),
    };
  });
}"""


#: What the wait for Run All needs of each cell, read without layout (no innerText, no offsetHeight):
#: polled every half second while the kernel runs, it must not take the kernel's processor.
PROGRESS = """() => {
  const cells = [...document.querySelectorAll('.jp-NotebookPanel:not(.lm-mod-hidden) .jp-Notebook .jp-Cell')];
  return cells.map(c => {
    const md = c.classList.contains('jp-MarkdownCell');
    const prompts = [...c.querySelectorAll('.jp-InputPrompt')].map(e => e.textContent);
    return {
      markdown: md,
      collapsed: !!c.querySelector('.jp-InputPlaceholder'),
      busy: prompts.some(t => t.includes('*')),
      prompted: prompts.some(t => /\\[(\\d+|\\*)\\]/.test(t)),
      executed: md || !c.querySelector('.jp-InputArea-prompt') || prompts.some(t => /\\[\\d+\\]/.test(t)),
      errors: [...c.querySelectorAll('.jp-OutputArea-output')]
        .filter(o => o.dataset.mimeType === 'application/vnd.jupyter.stderr' || o.querySelector('.jp-RenderedText[data-mime-type="application/vnd.jupyter.stderr"]'))
        .map(o => o.textContent).filter(t => /Error|Traceback/.test(t)),
    };
  });
}"""


@dataclass
class LabRun:
    """What one notebook showed after Run All."""

    name: str
    cells: list[dict] = field(default_factory=list)
    unresolved: set[str] = field(default_factory=set)
    retries: int = 0


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def lab_dir(tmp_path_factory) -> Path:
    """The server's folder: ``notebooks/`` holds a copy of the book's notebooks."""
    work = tmp_path_factory.mktemp("lab")
    shutil.copytree(ROOT / "notebooks", work / "notebooks")
    if PT_SOURCES.is_dir():
        shutil.copytree(PT_SOURCES, work / "notebooks" / "pt")
    return work


@pytest.fixture(scope="module")
def lab_url(lab_dir):
    """A JupyterLab server on localhost serving the copy of notebooks/."""
    work = lab_dir
    settings = work / "settings"
    for name, value in LAB_SETTINGS.items():
        path = settings / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(value))
    port = _free_port()
    env = {
        **os.environ,
        "JUPYTERLAB_SETTINGS_DIR": str(settings),
        "JUPYTER_CONFIG_DIR": str(work / "config"),
        "JUPYTER_RUNTIME_DIR": str(work / "runtime"),
        "JUPYTERLAB_WORKSPACES_DIR": str(work / "workspaces"),
    }
    env.pop("MPLBACKEND", None)
    log = open(work / "server.log", "w")
    server = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "jupyterlab",
            "--no-browser",
            f"--port={port}",
            "--ip=127.0.0.1",
            "--ServerApp.token=",
            "--ServerApp.password=",
            "--ServerApp.disable_check_xsrf=True",
            "--allow-root",
            f"--ServerApp.root_dir={work / 'notebooks'}",
        ],
        env=env,
        stdout=log,
        stderr=subprocess.STDOUT,
    )
    url = f"http://127.0.0.1:{port}/"
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                urllib.request.urlopen(url + "api/status", timeout=2)
                break
            except OSError:
                if server.poll() is not None or time.monotonic() > deadline:
                    pytest.fail(f"JupyterLab did not start: {(work / 'server.log').read_text()[-2000:]}")
                time.sleep(0.5)
        yield url
    finally:
        server.terminate()
        try:
            server.wait(timeout=20)
        except subprocess.TimeoutExpired:
            server.kill()
        log.close()


@pytest.fixture(scope="module")
def lab_browser():
    """Headless Chromium for JupyterLab, with a Playwright of its own that stops
    with this module (Playwright's sync API cannot run twice at once: the site
    tests start theirs later)."""
    executable = chromium_path()
    if executable is None:
        skip_or_fail(f"no Chromium found for the JupyterLab test: {INSTALL_CHROMIUM}")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=executable, headless=True, args=CHROMIUM_FLAGS)
        try:
            yield browser
        finally:
            browser.close()


def run_all_cells(page) -> None:
    """Click Run > Run All Cells, as a reader does."""
    page.click(".lm-MenuBar-itemLabel:text-is('Run')")
    page.click(".lm-Menu-itemLabel:text-is('Run All Cells')")
    time.sleep(0.3)


def settled_cells(page, timeout_s: float = 10.0) -> list[dict]:
    """The cells as :data:`INSPECT` reports them once jupyterlab-myst has rendered the markdown:
    two reports in a row, 0.4 s apart, that are the same (its {eval}s fill in after the kernel
    answers); the last report if they never settle within ``timeout_s``."""
    deadline = time.monotonic() + timeout_s
    time.sleep(0.4)
    cells = page.evaluate(INSPECT)
    while time.monotonic() < deadline:
        time.sleep(0.4)
        again = page.evaluate(INSPECT)
        if again == cells:
            break
        cells = again
    return cells


def run_all(browser, url: str, name: str, shot: Path, run_cells: bool = True) -> LabRun:
    """Open ``name`` in JupyterLab, run all cells (unless ``run_cells`` is false), wait, and
    inspect the cells."""
    run = LabRun(name)
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    page.set_default_timeout(60_000)

    page.route(
        "**/*",
        lambda r: (
            r.continue_() if r.request.url.startswith(url) or r.request.url.startswith("data:") else r.abort()
        ),
    )
    try:
        page.goto(f"{url}lab/tree/{name}?reset")  # ?reset: no tabs restored from a previous notebook
        page.wait_for_selector(".jp-NotebookPanel .jp-Notebook .jp-Cell")
        time.sleep(2)
        if page.locator(".jp-Dialog .jp-mod-accept").count():  # "Select Kernel" on a slow start
            page.click(".jp-Dialog .jp-mod-accept")
        page.wait_for_selector(".jp-Notebook-ExecutionIndicator[data-status='idle']", timeout=120_000)
        if not run_cells:
            run.cells = settled_cells(page)
            return run
        run_all_cells(page)
        started = time.monotonic()
        deadline, quiet = started + RUN_TIMEOUT_S, 0
        while True:
            cells = page.evaluate(PROGRESS)
            idle = page.locator(".jp-Notebook-ExecutionIndicator[data-status='idle']").count() > 0
            code = [c for c in cells if not c["markdown"] and not c["collapsed"]]
            if idle and time.monotonic() - started > RETRY_AFTER_S and not any(c["busy"] for c in cells):
                if code and not any(c["prompted"] for c in code) and run.retries < 2:
                    # JupyterLab dropped the request: a kernel that reported idle before
                    # its connection was ready (seen once in about twenty notebooks)
                    run.retries += 1
                    run_all_cells(page)
                    started = time.monotonic()
                    continue
            # done: every code cell ran, or one failed (Run All stops there),
            # and the kernel stayed idle for three polls in a row (a second)
            done = all(c["executed"] for c in cells) or any(c["errors"] for c in cells)
            quiet = quiet + 1 if idle and done and not any(c["busy"] for c in cells) else 0
            if quiet >= 3:
                break
            if time.monotonic() > deadline:
                page.screenshot(path=str(shot.with_name(shot.stem + "-timeout.png")), full_page=True)
                status = page.locator(".jp-Notebook-ExecutionIndicator").get_attribute("data-status")
                waiting = [i for i, c in enumerate(cells) if not c["executed"]]
                busy = [i for i, c in enumerate(cells) if c["busy"]]
                pytest.fail(
                    f"{name}: Run All did not finish in {RUN_TIMEOUT_S} s (kernel {status!r}, "
                    f"cells not run {waiting}, busy {busy} of {len(cells)})"
                )
            time.sleep(0.33)
        run.cells = settled_cells(page)
        run.unresolved = {u for c in run.cells for u in c["unresolved"]}
        page.screenshot(path=str(shot))
    finally:
        page.close()
    return run


class LabRuns(dict):
    """Each notebook run once, when a test first asks for it (``-k`` runs fewer)."""

    def __init__(self, browser, url: str, shots: Path):
        super().__init__()
        self.browser, self.url, self.shots = browser, url, shots

    def __missing__(self, name: str) -> LabRun:
        _source(name)  # a Portuguese notebook that make book has not written skips (fails under CI)
        self[name] = run_all(self.browser, self.url, name, self.shots / name.replace(".ipynb", ".png"))
        return self[name]


@pytest.fixture(scope="module")
def lab_runs(lab_browser, lab_url) -> LabRuns:
    shots = ROOT / "_build" / "screenshots" / "jupyterlab"
    shots.mkdir(parents=True, exist_ok=True)
    return LabRuns(lab_browser, lab_url, shots)


def _source(name: str):
    if name.startswith("pt/"):
        if not (PT_SOURCES / Path(name).name).is_file():
            skip_or_fail(f"the Portuguese notebooks are not in {PT_SOURCES}: run `make book`")
        return nbformat.read(PT_SOURCES / Path(name).name, as_version=4).cells
    return nbformat.read(ROOT / "notebooks" / name, as_version=4).cells


@pytest.mark.slow
@pytest.mark.parametrize("name", ALL_NOTEBOOKS)
def test_every_cell_is_shown(lab_runs, name):
    assert len(lab_runs[name].cells) == len(_source(name)), "JupyterLab did not show every cell"


@pytest.mark.slow
@pytest.mark.parametrize("name", ALL_NOTEBOOKS)
def test_figures_are_visible_outputs(lab_runs, name):
    cells = lab_runs[name].cells
    expected = [i for i, c in enumerate(_source(name)) if c.cell_type == "code" and "plt.show()" in c.source]
    missing = [i for i in expected if cells[i]["images"] < 1]
    assert not missing, f"{name}: cells {missing} show no figure after Run All"


@pytest.mark.slow
@pytest.mark.parametrize("name", ALL_NOTEBOOKS)
def test_no_error_output(lab_runs, name):
    errors = {i: c["errors"] for i, c in enumerate(lab_runs[name].cells) if c["errors"]}
    assert not errors, f"{name}: {errors}"


@pytest.mark.slow
@pytest.mark.parametrize("name", ALL_NOTEBOOKS)
def test_markdown_shows_no_raw_myst_and_every_number(lab_runs, name):
    problems = []
    for i, (cell, src) in enumerate(zip(lab_runs[name].cells, _source(name))):
        if not cell["markdown"]:
            continue
        if (
            not cell["text"].strip()
            and src.source.strip()
            and not cell["collapsed"]
            and cell["visible"]  # a cell hidden under a solution's gate has no layout
            and "{solution-end}" not in src.source  # the end marker renders nothing
            and not src.source.startswith("---")  # nor the front matter that numbers the chapter
        ):
            problems.append(f"cell {i}: rendered empty")
        raw = RAW_MYST.search(cell["prose"])
        if raw:
            problems.append(f"cell {i}: raw markup {raw.group(0)!r}")
        if re.search(r"\b\w*Error\b", cell["text"]) and "Error" not in src.source:
            problems.append(f"cell {i}: an {{eval}} failed: {cell['text'][:200]!r}")
    assert not problems, f"{name}:\n" + "\n".join(problems)


@pytest.mark.slow
@pytest.mark.parametrize("name", ALL_NOTEBOOKS)
def test_only_citations_are_unresolved(lab_runs, name):
    assert lab_runs[name].unresolved <= BIB_KEYS, (
        f"{name}: references that read as bare labels in JupyterLab: "
        f"{sorted(lab_runs[name].unresolved - BIB_KEYS)}"
    )


@pytest.mark.slow
@pytest.mark.parametrize("name", ALL_NOTEBOOKS)
def test_solutions_are_collapsed(lab_runs, name):
    """After Run All: every dropdown of a solution is closed, its code collapsed."""
    cells, problems, inside = lab_runs[name].cells, [], False
    for i, src in enumerate(_source(name)):
        starts = src.cell_type == "markdown" and "{solution-start}" in src.source
        ends = src.cell_type == "markdown" and "{solution-end}" in src.source
        inside = inside or starts
        if inside and cells[i]["openDetails"]:
            problems.append(f"cell {i}: a dropdown of a solution is open")
        if inside and src.cell_type == "code" and not cells[i]["collapsed"]:
            problems.append(f"cell {i}: a solution's code is not collapsed")
        if inside and src.cell_type == "markdown" and not (starts or ends) and not cells[i]["details"]:
            problems.append(f"cell {i}: a solution's prose is not in a dropdown")
        if ends:
            inside = False
    assert not problems, f"{name}:\n" + "\n".join(problems)


def evals_left_as_source(cells: list[dict], sources) -> list[str]:
    """The ``{eval}`` expressions that a rendered markdown cell shows as their source.

    jupyterlab-myst renders an expression whose value it does not have as
    inline code holding the expression, so any ``code`` element whose text is
    one of the cell's expressions is a number the reader does not see.
    """
    left = []
    for i, (cell, src) in enumerate(zip(cells, sources)):
        if src.cell_type != "markdown" or not cell["markdown"]:
            continue
        expressions = set(EVAL.findall(src.source))
        left += [f"cell {i}: {code!r}" for code in cell["codes"] if code.strip() in expressions]
    return left


def is_hidden_check(src) -> bool:
    """A code cell that the site removes: a check the reader does not see. (A markdown cell
    tagged ``remove-cell`` is written for JupyterLab alone, to be read there.)"""
    return src.cell_type == "code" and "remove-cell" in src.metadata.get("tags", [])


def shown_hidden_parts(cells: list[dict], sources) -> list[str]:
    """Hidden check cells whose code or output a reader sees."""
    shown = []
    for i, (cell, src) in enumerate(zip(cells, sources)):
        if not is_hidden_check(src):
            continue
        if cell["inputShown"]:
            shown.append(f"cell {i}: its code is shown")
        elif cell["placeholder"].strip() and not cell["placeholder"].strip().startswith("#"):
            shown.append(
                f"cell {i}: its collapsed first line shows code: {cell['placeholder'].strip()[:60]!r}"
            )
        if cell["outputsShown"]:
            shown.append(f"cell {i}: its output is shown: {cell['outputsShown'][0][:80]!r}")
    return shown


def shown_answers(cells: list[dict], sources) -> list[str]:
    """Outputs of a solution's cells that show without a click."""
    return [
        f"cell {i}: {cell['outputsShown'][0][:80]!r}"
        for i, (cell, src) in enumerate(zip(cells, sources))
        if "solution" in src.metadata.get("tags", []) and src.cell_type == "code" and cell["outputsShown"]
    ]


def exercise_numbers(cells: list[dict], sources) -> list[str]:
    """The numbers that JupyterLab gives the notebook's exercises, in order ("2.1", ...)."""
    numbers = []
    for cell, src in zip(cells, sources):
        if src.cell_type == "markdown" and exercise_labels(src.source):
            found = re.search(r"(?:Exercise|Exercício)\s+(\d+(?:\.\d+)*)", cell["text"])
            numbers.append(found[1] if found else "no number")
    return numbers


def open_gates(cells: list[dict], sources) -> list[str]:
    """Solutions whose gate is open: a cell between a gate's two headings that is on the page."""
    lab, problems, inside = jupyterlab_cells(), [], False
    for i, (cell, src) in enumerate(zip(cells, sources)):
        text = src.source.strip() if src.cell_type == "markdown" else ""
        gate = src.get("id", "").endswith("-gate") and "solution" in src.metadata.get("tags", [])
        if text == lab.GATE_OPEN or gate:  # a gate's heading, in the notebook's language
            inside = True
            if not cell["visible"]:
                problems.append(f"cell {i}: the gate's heading is not shown")
        elif text == lab.GATE_CLOSE or src.get("id", "").endswith("-gate-end"):
            inside = False
        elif inside and cell["visible"]:
            problems.append(f"cell {i}: a solution's cell shows without a click")
    return problems


#: A Markdown table's alignment row, as it reads when the table is shown as text.
PIPE_TABLE = re.compile(r"\|\s*:?-{3,}:?\s*\|")


def tables_shown_as_text(cells: list[dict], sources) -> list[str]:
    """Outputs that show a Markdown table as its pipes (``| a | b |`` over ``|---|---|``)."""
    return [
        f"cell {i}: {text[:80]!r}"
        for i, cell in enumerate(cells)
        for text in cell["outputsShown"]
        if PIPE_TABLE.search(text)
    ]


#: What a student must not see after Run All, each found by one detector (and each detector
#: proved on a planted defect below).
DETECTORS = {
    "{eval} expressions shown as their source": evals_left_as_source,
    "hidden checks shown": shown_hidden_parts,
    "solution outputs shown without a click": shown_answers,
    "solutions outside a closed gate": open_gates,
    "tables shown as text": tables_shown_as_text,
}


@pytest.mark.slow
@pytest.mark.parametrize("what", DETECTORS)
@pytest.mark.parametrize("name", ALL_NOTEBOOKS)
def test_a_student_sees_what_the_site_shows(lab_runs, name, what):
    found = DETECTORS[what](lab_runs[name].cells, _source(name))
    assert not found, f"{name}: {what}:\n" + "\n".join(found)


@pytest.mark.slow
@pytest.mark.parametrize("name", ALL_NOTEBOOKS)
def test_a_table_a_cell_writes_is_a_table(lab_runs, name):
    """A cell that writes a table (bikelib.tables.markdown_table, or the notation page's) shows
    a table in JupyterLab, as on the site."""
    cells, sources = lab_runs[name].cells, _source(name)
    writers = [
        i
        for i, s in enumerate(sources)
        if s.cell_type == "code" and "markdown_table(" in s.source and not is_hidden_check(s)
    ]
    missing = [f"cell {i}" for i in writers if not cells[i]["tables"]]
    assert not missing, f"{name}: cells that write a table but show none: {missing}"


@pytest.mark.slow
@pytest.mark.parametrize("name", ALL_NOTEBOOKS)
def test_exercises_are_numbered_as_on_the_site(lab_runs, name):
    assert exercise_numbers(lab_runs[name].cells, _source(name)) == expected_exercise_numbers(
        f"notebooks/{Path(name).stem}"
    )


@pytest.mark.slow
@pytest.mark.parametrize("name", PT_NOTEBOOKS)
def test_a_portuguese_notebook_reads_in_portuguese(lab_runs, name):
    """After Run All, the Portuguese notebook's prose and what its code prints are Portuguese (but
    names and symbols). (JupyterLab's outputs are read to 200 characters here, which end at other
    numbers in each language: the site's test compares the numbers of every output.)"""
    from tests.browser.test_site_editions import english_blocks, english_left

    pt, en = lab_runs[name].cells, lab_runs[Path(name).name].cells
    assert len(pt) == len(en)
    prose = [c["prose"] for c in pt if c["markdown"] and c["visible"]]
    assert not english_blocks([" ".join(p.split()) for p in prose]), english_blocks(prose)
    outputs_en = [" ".join(" ".join(c["outputsShown"]).split()) for c in en if not c["markdown"]]
    outputs_pt = [" ".join(" ".join(c["outputsShown"]).split()) for c in pt if not c["markdown"]]
    assert sum(bool(o) for o in outputs_pt) >= 5
    assert english_left(outputs_en, outputs_pt) == []


PLANTED = "planted_defects.ipynb"


def planted_notebook() -> nbformat.NotebookNode:
    """A notebook with one of each defect that the tests above look for, as a student would see
    it on opening (not run): an {eval} shown as its source, a hidden check's code, a solution's
    output without a gate, an exercise without the chapter's numbering, and a table printed as text."""
    from nbformat.v4 import new_code_cell, new_markdown_cell, new_output

    return nbformat.v4.new_notebook(
        cells=[
            new_markdown_cell('# Planted\n\nThe answer is {eval}`f"{x + 1:.2f}"` m/s.'),
            new_code_cell("x = 41", metadata={"tags": ["remove-cell"]}),
            new_code_cell(
                "assert x == 41", metadata={"tags": ["remove-cell"], "jupyter": {"source_hidden": True}}
            ),
            new_markdown_cell("```{exercise}\n:label: ex-planted\n\nFind x.\n```"),
            new_code_cell(
                "print(x + 1)",
                metadata={"tags": ["solution"], "jupyter": {"source_hidden": True}},
                outputs=[new_output("stream", name="stdout", text="42\n")],
                execution_count=1,
            ),
            new_code_cell(
                "print(table)",
                outputs=[
                    new_output("stream", name="stdout", text="| v | stable |\n|---:|---|\n| 5 | yes |\n")
                ],
                execution_count=2,
            ),
        ]
    )


@pytest.mark.slow
def test_the_detectors_see_planted_defects(lab_browser, lab_url, lab_dir):
    """Positive control: each detector fails on a notebook that has its defect."""
    nb = planted_notebook()
    nbformat.write(nb, lab_dir / "notebooks" / PLANTED)
    shots = ROOT / "_build" / "screenshots" / "jupyterlab"
    shots.mkdir(parents=True, exist_ok=True)
    cells = run_all(lab_browser, lab_url, PLANTED, shots / "planted.png", run_cells=False).cells
    assert evals_left_as_source(cells, nb.cells) == ["cell 0: 'f\"{x + 1:.2f}\"'"]
    assert shown_hidden_parts(cells, nb.cells) == [
        "cell 1: its code is shown",
        "cell 2: its collapsed first line shows code: 'assert x == 41'",
    ]
    assert shown_answers(cells, nb.cells) == ["cell 4: '42\\n'"]
    assert tables_shown_as_text(cells, nb.cells) == ["cell 5: '| v | stable |\\n|---:|---|\\n| 5 | yes |\\n'"]
    assert exercise_numbers(cells, nb.cells) == ["1"]  # not "N.1": no numbering cell
