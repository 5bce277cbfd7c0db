# Jupyter Book 1 configuration (https://jupyterbook.org/en/stable/customize/config.html).
title: "Robotics 2 — the June 2024 exam, worked"
author: "The Robotics 2 worked-exam team"
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [_build, .venv, .pytest_cache, .git, node_modules, "**.ipynb_checkpoints", README.md, tests, src, benchmarks, scripts, "book/_errata/*"]

execute:
  # The notebooks are rendered with the outputs stored in them, which `make test` has just
  # compared (nbval) with a fresh execution. They are never re-executed at build time.
  execute_notebooks: "off"

parse:
  myst_enable_extensions: [amsmath, dollarmath, colon_fence, deflist, substitution]

html:
  use_repository_button: false
  home_page_in_navbar: true

# Launch buttons (Binder, Colab, JupyterHub) stay off until the book has a public repository:
# `make book REPO_URL=https://github.com/<org>/<repo>` turns them on (see scripts/book_config.py).
repository:
  url: ""
  branch: main

sphinx:
  extra_extensions: [sphinx_proof, sphinx_exercise]
  config:
    numfig: true
    math_numfig: true
    math_eqref_format: "({number})"
    # sphinx-exercise: `make book-practice` sets this to true and builds the book without solutions.
    hide_solutions: false
