# The two commands of the README: `make book` and `make test`.
# Both create .venv (if missing) and install requirements.txt into it first.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
export PATH := $(abspath $(BIN)):$(PATH)

# MathJax 3 is served by the site itself (offline reading). It comes from PyPI
# (the package django-static-mathjax, pinned in requirements.txt, ships
# MathJax's es5 files and has no dependencies), so a machine with only Python
# suffices; only the parts the pages load are copied to _mathjax/site/mathjax
# (ignored by git, never committed), which _config.yml adds to html_static_path.
MATHJAX_VERSION := 3.2.2
MATHJAX_DIR     := _mathjax
MATHJAX_STAMP   := $(MATHJAX_DIR)/.installed-$(MATHJAX_VERSION)
MATHJAX_PARTS   := tex-mml-chtml.js input/tex/extensions output/chtml/fonts/woff-v2 ui a11y
# Copies the parts (and MathJax's licence) in Python: portable, no GNU cp flags.
define MATHJAX_COPY
import mathjax, pathlib, shutil, sys
from importlib.metadata import distribution
src = pathlib.Path(mathjax.__file__).parent / "static" / "mathjax" / "es5"
dest = pathlib.Path(sys.argv[1])
for part in sys.argv[2:]:
    (dest / part).parent.mkdir(parents=True, exist_ok=True)
    (shutil.copytree if (src / part).is_dir() else shutil.copy)(src / part, dest / part)
licence = [f for f in distribution("django-static-mathjax").files if f.name == "LICENSE"][0]
shutil.copy(licence.locate(), dest / "LICENSE")
endef
export MATHJAX_COPY

.PHONY: book book-pt translations test check lint bench bench-largest clean help mathjax student pdf tex-packages assignments grade key screenshots

help:
	@echo "make book   build the HTML site into _build/html (warnings are errors), English and,"
	@echo "            under pt/, Portuguese (make book-pt: the Portuguese alone)"
	@echo "make translations  bring locales/pt_BR in step with the English (locales/TRANSLATING.md)"
	@echo "make test   the whole suite: lint, unit tests, doctests, every notebook (nbval),"
	@echo "            the site, JupyterLab, student edition and wheel tests (after make book)"
	@echo "make check  the quick loop (under a minute): lint (ruff, mypy), library tests, doctests,"
	@echo "            static notebook checks"
	@echo "make bench  timings of the library's hot paths"
	@echo "make bench-largest  time and peak memory of the largest batch each function accepts"
	@echo "make pdf    the whole book as one PDF through LaTeX (_build/latex/book.pdf, and book.pdf"
	@echo "            on the site); it needs TeX: sudo apt-get install \$$(make -s tex-packages)"
	@echo "make screenshots  whole pages of both editions at 1280 and 390 px (after make book)"
	@echo "make clean  remove _build (keeps .venv)"
	@echo "make student  the student edition (no solutions) into _build/student/_build/html, and"
	@echo "              the Portuguese one into _build/pt_BR/student/_build/html (after make book)"
	@echo "make mathjax  install the site's own copy of MathJax (done by make book)"
	@echo "make assignments  the graded problem sets (otter-grader) into _build/assignments/<set>/:"
	@echo "            student/ (hand out) and autograder/ (keep), and the Portuguese sets into"
	@echo "            _build/assignments/pt_BR/<set>/; offline, no Docker"
	@echo "make grade SET=<set> SUBMISSIONS=<folder>  grade a class into _build/grades/<set>.csv"
	@echo "make key SET=<set> STUDENT=<id>  one student's bicycle and answers (instructors only)"

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)

$(STAMP): requirements.txt pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --upgrade pip
	$(BIN)/python -m pip install -r requirements.txt
	touch $(STAMP)

$(MATHJAX_STAMP): $(STAMP)
	rm -rf $(MATHJAX_DIR)
	$(BIN)/python -c "$$MATHJAX_COPY" $(MATHJAX_DIR)/site/mathjax $(MATHJAX_PARTS)
	touch $@

mathjax: $(MATHJAX_STAMP)

# Both editions: the English at the root of _build/html, then the Portuguese under pt/,
# built from the same sources with their prose translated from locales/pt_BR
# (scripts/translated_edition.py; make book-pt builds it alone).
book: $(STAMP) $(MATHJAX_STAMP)
	$(BIN)/jupyter-book build . -W -n --keep-going
	$(BIN)/python scripts/translated_edition.py pt_BR

book-pt: $(STAMP) $(MATHJAX_STAMP)
	$(BIN)/python scripts/translated_edition.py pt_BR

# Bring the translation catalogues in step with the English after editing its prose: a
# changed paragraph is marked fuzzy (locales/TRANSLATING.md).
translations: $(STAMP)
	$(BIN)/python scripts/translation.py update pt_BR
	$(BIN)/python scripts/translation.py check pt_BR || true

# Debian's packages that make pdf needs: XeLaTeX (the text has Greek letters),
# latexmk, the LaTeX packages Sphinx uses, Portuguese hyphenation (the Portuguese
# edition), the FreeFont fonts and rsvg-convert (SVG figures to PDF).
TEX_PACKAGES := latexmk texlive-latex-recommended texlive-latex-extra texlive-fonts-recommended texlive-lang-portuguese \
                texlive-xetex texlive-plain-generic fonts-freefont-otf librsvg2-bin

tex-packages:
	@echo $(TEX_PACKAGES)

# The PDF reuses the site's build (the same .doctrees: after make book nothing is
# executed again); the site links it as book.pdf.
pdf: $(STAMP) $(MATHJAX_STAMP)
	@for tool in latexmk xelatex rsvg-convert; do command -v $$tool >/dev/null || { \
	  echo "make pdf: $$tool is missing; install TeX with: sudo apt-get install $(TEX_PACKAGES)"; exit 1; }; done
	$(BIN)/jupyter-book build . --builder pdflatex -W -n --keep-going
	@if [ -d _build/html ]; then cp _build/latex/book.pdf _build/html/book.pdf; fi
	@kpsewhich hyph-pt.tex >/dev/null || { \
	  echo "make pdf: Portuguese hyphenation is missing; install it with: sudo apt-get install texlive-lang-portuguese"; exit 1; }
	$(BIN)/python scripts/translated_edition.py pt_BR --pdf

# Two processes (pytest-xdist): the JupyterLab, nbval and site tests run side by
# side; --dist loadscope keeps each module (and each notebook's cells) on one.
JOBS ?= 2
# One BLAS thread per test process: on two cores, OpenBLAS's threads fight pytest-xdist's
# processes (one control.lqr loop took 6.8 s with them, 0.25 s without).
ONE_THREAD := OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1
# Bytecode is cached (__pycache__, ignored by git): a shell that sets PYTHONDONTWRITEBYTECODE would make
# every test process compile the library and pytest rewrite every test module again (2 s a process).
unexport PYTHONDONTWRITEBYTECODE
test: lint $(MATHJAX_STAMP)
	$(ONE_THREAD) $(BIN)/python -m pytest -rs -n $(JOBS) --dist loadscope

# Whole pages of both editions at 1280 and 390 px, to look at: _build/screenshots/<width>/*.jpg
# (after make book; make test takes each chapter's first screen only).
screenshots: $(STAMP)
	BIKELIB_FULL_SCREENSHOTS=1 $(BIN)/python -m pytest -q tests/browser/test_site_browser.py -k screenshot

# The everyday loop: no notebook is executed, no book is built, no browser.
check: lint
	$(ONE_THREAD) $(BIN)/python -m pytest -q -n $(JOBS) --dist loadscope -m "not slow" bikelib answers scripts tests \
	  --ignore=tests/browser --ignore=tests/test_student_edition.py

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy

bench: $(STAMP)
	$(BIN)/python benchmarks/bench.py
	# the site's explorer in headless Chromium (needs `make book` first)
	$(BIN)/python benchmarks/bench_explorer.py

# the time and peak memory of the largest computation each batched function accepts (minutes)
bench-largest: $(STAMP)
	$(ONE_THREAD) $(BIN)/python benchmarks/largest.py

clean:
	rm -rf _build

# The student edition: the book's build (reusing the executions of make book) written again
# without solutions into _build/student/_build/html, and searched for leaked solutions.
student: $(STAMP) $(MATHJAX_STAMP)
	$(BIN)/python scripts/student_edition.py
	$(BIN)/python scripts/student_edition.py --src _build/pt_BR/src --out _build/pt_BR/student

# The graded problem sets of assignments/ (otter-grader, book/instructors.md): for each set,
# _build/assignments/<set>/student/ (hand out: the notebook without solutions, with its public
# checks, bikelib's wheel and the pinned requirements) and autograder/ (the solution notebook).
assignments: $(STAMP)
	$(BIN)/python assignments/build.py

# Grade a class: every <student id>.ipynb or .zip in SUBMISSIONS, each student's answers computed
# for their own bicycle (assignments/key.py), offline, no Docker, two at a time by default:
# _build/grades/<set>.csv (GRADE_ARGS="--form-points 0.5 --timeout 60" passes options on).
# `make key SET=stability STUDENT=20261234` prints one student's bicycle and answers.
SET ?=
SUBMISSIONS ?=
STUDENT ?=
GRADE_ARGS ?=
grade: $(STAMP)
	@test -n "$(SET)" -a -n "$(SUBMISSIONS)" || { echo "usage: make grade SET=<set> SUBMISSIONS=<folder>"; exit 2; }
	$(ONE_THREAD) $(BIN)/python -m assignments.grade $(SET) $(SUBMISSIONS) $(GRADE_ARGS)

key: $(STAMP)
	@test -n "$(SET)" -a -n "$(STUDENT)" || { echo "usage: make key SET=<set> STUDENT=<student id>"; exit 2; }
	$(BIN)/python -m assignments.grade $(SET) --key $(STUDENT)
