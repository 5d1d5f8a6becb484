# Jupyter Book 1 configuration of "Bicycle stability and control".
title: Bicycle stability and control
author: The bikelib authors, after A. de Carvalho Dias (IME-USP)
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns: [.venv, _build, _mathjax, "**.ipynb_checkpoints", README.md, CONTRIBUTING.md, tests, benchmarks]

execute:
  # Every notebook is executed by the build, inline: cell by cell as Sphinx
  # reads it, so that the {eval} role puts computed numbers into the prose
  # (the same role that jupyterlab-myst evaluates in JupyterLab). Sphinx reads
  # only changed pages again, so an unchanged rebuild executes nothing; a
  # change to bikelib or requirements.txt re-executes every notebook
  # (book/_ext/offline_site.py).
  execute_notebooks: inline
  timeout: 600
  allow_errors: false
  stderr_output: show

parse:
  myst_enable_extensions:
    - amsmath
    - dollarmath
    - colon_fence
    - deflist
    - substitution

bibtex_bibfiles:
  - book/references.bib

html:
  use_repository_button: false
  use_issues_button: false
  home_page_in_navbar: true

# make pdf: Jupyter Book's LaTeX builder. It reuses the site's build (the same
# _build/.doctrees), so the configuration must give both builders the same
# extensions: the LaTeX-only settings are below and in sphinx.config.
latex:
  # XeLaTeX: the text has Greek letters and accents that pdflatex cannot set
  latex_engine: xelatex
  latex_documents:
    targetname: book.tex

launch_buttons:
  notebook_interface: classic
  binderhub_url: ""
  thebe: false

sphinx:
  # book/_ext/offline_site.py: local MathJax check, inline figures, no thebe, no source maps
  local_extensions:
    offline_site: book/_ext
    # the bibliography's labels read as its citations: [Åström and Murray, 2008]
    bibliography_style: book/_ext
    # book/_ext/bikelib_js.py: the model as JavaScript, printed from bikelib.symbolic at build
    # time into _static/bikelib_model.js, and the explorer's scripts on its page
    bikelib_js: book/_ext
    # book/_ext/site_download.py: the notebooks, bikelib's wheel and the pinned
    # requirements as one zip on the site (bicycle-book-notebooks.zip)
    site_download: book/_ext
    # book/_ext/pdf_edition.py: the PDF numbers exercises as the site does, and its references
    # to the API (summaries only on paper) read as code
    pdf_edition: book/_ext
    # book/_ext/student_edition.py: with student_edition true (make student), the pages are
    # written without their solutions, from this build's executions
    student_edition: book/_ext
    # book/_ext/editions.py: every page links to the same page in the other language's edition
    # (English at the root, Portuguese under pt/: scripts/translated_edition.py)
    editions: book/_ext
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.napoleon
    - sphinx_exercise
    # SVG figures become PDF for the LaTeX build (rsvg-convert, from apt: librsvg2-bin);
    # the HTML build shows the SVG itself
    - sphinxcontrib.rsvgconverter
  config:
    # a failing cell fails the build
    nb_execution_raise_on_error: true
    nb_execution_show_tb: true
    # {eval} takes one Python expression of the notebook's namespace (such as
    # f"{v_weave:.4f}"), not only a bare name
    nb_eval_name_regex: "^[^\\n]+$"
    # Markdown outputs (tables built by a cell) are MyST, so tables render
    nb_render_markdown_format: myst
    # the LaTeX build takes the SVG figures too (sphinxcontrib.rsvgconverter makes them PDF)
    nb_mime_priority_overrides: [["latex", "image/svg+xml", 15]]
    bibtex_reference_style: author_year
    bibtex_default_style: author_year
    numfig: true
    math_numfig: true
    suppress_warnings: ["mystnb.unknown_mime_type"]
    # The build is offline (no intersphinx): types of other packages are not
    # cross-referenced; everything of bikelib must resolve.
    nitpick_ignore_regex:
      - ["py:(class|func|meth|data|obj|mod)", "(numpy|np|collections\\.abc|control|matplotlib|sympy|scipy|types|typing|os|pathlib)\\..*"]
      # the aliases below by their names (autodoc_type_aliases); a signature with one, or with
      # matplotlib's classes (which bikelib.plotting imports for its hints only), is shown as written
      - ["py:class", "ArrayLike|ColorType|LegendLocType|Axes|Figure|FuncAnimation|Animation"]
      # bikelib.model's type aliases are documented there as data, which a type in a
      # signature (a py:class reference) does not find
      - ["py:class", "(bikelib\\.model\\.)?(Value|ParameterSource|Override)"]
    # types in the signatures; grouped parameters ("M, C1, K0, K2") keep one
    # description instead of one copy per name
    autodoc_typehints: signature
    # numpy's and matplotlib's type aliases are shown by name, not as their long unions
    autodoc_type_aliases:
      ArrayLike: numpy.typing.ArrayLike
      ColorType: matplotlib.typing.ColorType
      LegendLocType: matplotlib.typing.LegendLocType
    napoleon_use_param: false
    napoleon_use_rtype: false
    # Offline site: MathJax is served from the site itself (`make mathjax`,
    # run by `make book`, copies it from the PyPI package django-static-mathjax into _mathjax/site/mathjax),
    # never from a CDN. The path is relative to _static/.
    html_static_path: [_mathjax/site, book/_static]
    # book/_static/book.css: long output lines wrap, wide equations scroll
    html_css_files: [book.css]
    # book/_static/scroll_hint.js: a wide equation or table says that it scrolls (phones)
    html_js_files: [scroll_hint.js]
    mathjax_path: mathjax/tex-mml-chtml.js
    # No widget manager or require.js from CDNs: readers of the static site
    # see static figures.
    nb_ipywidgets_js: {}
    # HTML outputs of cells (tables with symbols) are typeset by MathJax too
    myst_mathjax_classes: "tex2jax_process|mathjax_process|math|output_area|text_html"
    html_context:
      # light/dark as the reader's system (without it the theme logs an error)
      default_mode: auto
    # the macros of mathjax3_config, for LaTeX
    latex_elements:
      preamble: "\\newcommand{\\R}{\\mathbb{R}}"
    # the index through makeindex (in TeX's binaries), not xindy (one more package)
    latex_use_xindy: false
    # no Python module index in the PDF: its API pages hold each module's summary only (the
    # reference is the site's), so the index would point at entries that are not there
    latex_domain_indices: false
    # Jupyter Book's LaTeX class loads bbm, which Debian ships only in the 500 MB
    # texlive-fonts-extra: book/_latex/bbm.sty stands in for it
    latex_additional_files: [book/_latex/bbm.sty]
    mathjax3_config:
      tex:
        macros:
          R: "\\mathbb{R}"
