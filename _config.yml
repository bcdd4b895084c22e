# Jupyter Book 1.x configuration. The book's root is the repository root.
# Reference: https://jupyterbook.org/en/stable/customize/config.html
title: "Reinforcement Learning — an executable course book"
author: "the rlnotes authors. Based on IKT-441 Lecture 2, Reinforcement Learning, by Per-Arne Andersen"
copyright: "2026"
logo: ""

# Only build the pages listed in _toc.yml, and never look into tooling folders.
only_build_toc_files: true
exclude_patterns:
  - .venv/**
  - node_modules/**
  - _build/**
  - "**/.ipynb_checkpoints"
  # hidden folders are read even with only_build_toc_files, so exclude them
  - ".*/**"
  - .pytest_cache/**
  - .ruff_cache/**
  - README.md
  - tests/**
  - src/**
  - .ci/**
  - tools/**
  - templates/**

# Notebooks are stored with their outputs (refresh them with `make execute`);
# the book build never executes code.
execute:
  execute_notebooks: "off"

parse:
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - deflist
    - dollarmath

bibtex_bibfiles:
  - references.bib

# The one place for the repository URL: the repository and issue buttons,
# the Colab and Binder launch buttons and the notebook links derive from it.
# (The clone has no GitHub remote yet: rlnotes/rlnotes is a placeholder.)
repository:
  url: https://github.com/rlnotes/rlnotes
  path_to_book: ""
  branch: main

html:
  favicon: tools/book_assets/favicon.svg
  use_repository_button: true
  use_issues_button: true
  use_edit_page_button: false
  home_page_in_navbar: true

# Launch buttons are plain links to the online services: nothing is fetched
# until a reader clicks one (the book itself stays offline).
launch_buttons:
  notebook_interface: classic
  binderhub_url: https://mybinder.org
  colab_url: https://colab.research.google.com
  thebe: false

sphinx:
  extra_extensions:
    - sphinx_proof
    - sphinx_exercise
  # Offline book: local MathJax, no remote assets, chapter -> deck links.
  local_extensions:
    tools.sphinx_offline: .
  config:
    # MathJax 3 from _static (pinned in package-lock.json, copied by
    # tools/web_assets.py), not from a CDN.
    mathjax_path: mathjax/tex-mml-chtml.js
    # Contract 1: chapters numbered by their file prefix (00 -> 0, see
    # tools/sphinx_offline.py), and equations, figures, tables, exercises and
    # proofs numbered per chapter: (5.3), Figure 5.1, Exercise 5.2.
    numfig: true
    math_numfig: true
    numfig_secnum_depth: 1
    math_eqref_format: "({number})"
    numfig_format:
      figure: "Figure %s"
      table: "Table %s"
      code-block: "Listing %s"
      section: "Section %s"
    # No general index: the book has no index entries, so genindex.html
    # would be an empty page.
    html_use_index: false
    bibtex_reference_style: author_year
    # One place for the book's LaTeX macros, one per symbol, used by every
    # notebook and page and (through tools/slides.py) by the decks. Each
    # expands to exactly what the chapters wrote before, so nothing renders
    # differently. `tools/macros.py --check` (run by `make lint` through
    # tools/nbcheck.py) flags a spelled-out form; `--fix` rewrites it.
    # book/notation.md lists them (tests/test_macros.py keeps it in step).
    # \P and \S redefine TeX's pilcrow and section sign (never used in math).
    mathjax3_config:
      tex:
        macros:
          E: "\\mathbb{E}"
          P: "\\mathbb{P}"
          R: "\\mathcal{R}"
          S: "\\mathcal{S}"
          A: "\\mathcal{A}"
          Pcal: "\\mathcal{P}"
          Vpi: "V_\\pi"
          Qpi: "Q_\\pi"
          Vstar: "V_*"
          Qstar: "Q_*"
          pistar: "\\pi_*"
          supnorm: ["\\lVert #1 \\rVert_\\infty", 1]
          argmax: "\\operatorname*{arg\\,max}"
          argmin: "\\operatorname*{arg\\,min}"
