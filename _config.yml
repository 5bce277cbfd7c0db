# Jupyter Book 1 configuration (https://jupyterbook.org/en/stable/customize/config.html).
title: "Robotics 2 — the course's exercises, worked and practised"
author: "The Robotics 2 exercises team"
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [_build, .venv, .pytest_cache, .git, node_modules, assets, "**.ipynb_checkpoints", README.md, tests, src, benchmarks, scripts, "book/_errata/*"]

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
  # Merge sphinx.config into the Sphinx settings that Jupyter Book derives from this file (instead of
  # replacing them): html_theme_options below adds one key to the theme options that `html:` and
  # `repository:` produce (home page, repository and launch buttons) and keeps them.
  recursive_update: true
  # offline_book (src/offline_book): drops a duplicated sphinx-thebe script. (matplotlib's animations
  # need no CDN: the notebooks show them with helpers.ui.animation.animation_html.)
  # offline_book.edition: the {only} blocks and the {worked} role that differ in the practice edition.
  extra_extensions: [sphinx_proof, sphinx_exercise, offline_book, offline_book.edition]
  config:
    numfig: true
    math_numfig: true
    math_eqref_format: "({number})"
    # sphinx-exercise: `make book-practice` sets this to true and builds the book without solutions.
    hide_solutions: false
    # "full", or "practice" for `make book-practice` (no worked notebooks, no corrections; see
    # scripts/book_config.py and src/offline_book/edition.py)
    book_edition: full
    # A self-contained book: every script, style and font comes from the book's own files.
    # `make vendor` installs MathJax, require.js and the widget manager from the npm registry at the
    # versions pinned in assets/package-lock.json and copies them into assets/dist/vendor/, which
    # Sphinx copies into the book as vendor/ (html_extra_path; not _static, whose every .js/.css
    # Jupyter Book would load on every page). Relative script paths are relative to _static/.
    html_extra_path: [assets/dist]
    mathjax_path: ../vendor/mathjax/tex-mml-chtml.js
    # A notebook's Markdown output (a generated statement shown with display(Markdown(...))) is read
    # as MyST, like the pages, so that its $...$ math is typeset (CommonMark would leave it raw)
    nb_render_markdown_format: myst
    nb_ipywidgets_js:
      ../vendor/requirejs/require.js: {}
      r2-widgets-setup.js: {}
      ../vendor/html-manager/embed-amd.js:
        # a widget module that is not bundled is looked for here (a local 404), never on a CDN
        data-jupyter-widgets-cdn: no-widget-cdn/
    # The static book's own small files: the kernel note next to stored sliders (r2-kernel-note), and
    # the answer fields of the Practice part (r2-practice: it loads vendor/mathjs/ on those pages only).
    html_static_path: [assets/static]
    html_css_files: [r2-offline.css, r2-practice.css]
    html_js_files: [r2-offline.js, r2-practice.js]
    # One search field per page: pydata-sphinx-theme (0.17 and later) fills its top navbar with a second
    # "Search Ctrl+K" button unless navbar_persistent is set explicitly; sphinx-book-theme keeps its
    # own search field in the sidebar. An empty list leaves the navbar empty, so the theme leaves it out.
    html_theme_options:
      navbar_persistent: []
    # Two theme components in the book's own copy, with accessible names that match their text
    # (assets/templates/: the search button and the colour-mode switch).
    templates_path: [assets/templates]
    # pydata-sphinx-theme logs a console error on every page without a default mode: follow the reader's
    html_context:
      default_mode: auto
