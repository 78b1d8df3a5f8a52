# The documentation site: `make site` (docs/build_site.py) stages the generated parts and builds
# it into site/ in strict mode; tests/test_site.py builds it and opens every page in Chromium.
site_name: boomdeploy
site_description: Deployment and lock-up of flexible space booms, NASA TM-87617 reproduced, checked and extended
docs_dir: docs
site_dir: site
use_directory_urls: false       # the built site also works opened from disk (file://)
strict: true
exclude_docs: |
  build_site.py
validation:
  links:
    absolute_links: warn
    unrecognized_links: warn
    anchors: warn

theme:
  name: material
  font: false                   # no web fonts: the site must not need the network
  features:
    - navigation.sections
    - content.code.copy
  palette:
    primary: indigo

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences

plugins:
  - search
  - mkdocs-jupyter:
      include: ["notebooks/*.ipynb"]
      execute: false            # executed before the build, once (docs/build_site.py, the tests)
      include_source: true
      # MathJax from the package jupyter-server-mathjax, copied into the site by docs/build_site.py
      custom_mathjax_url: "../mathjax/MathJax.js?config=TeX-AMS-MML_HTMLorMML-full,Safe"
  - mkdocstrings:
      handlers:
        python:
          paths: [build/api-src]
          options:
            docstring_style: null
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            filters: ["!^_"]

nav:
  - Home: index.md
  - Reproducing the memo: reproduce.md
  - Gallery: gallery/index.md
  - Errata: errata.md
  - The Exudyn model: models.md
  - The reference table: reference.md
  - The ritz level: ritz.md
  - Plugging in an engine: engines.md
  - The result schema: schema.md
  - The MuJoCo engine: mujoco.md
  - Performance: performance.md
  - Reliability: reliability.md
  - Architecture: architecture.md
  - Notebooks:
      - notebooks.md
      - 01 · Parameters: notebooks/01_parameters.ipynb
      - 02 · Reduced equations: notebooks/02_reduced_equations.ipynb
      - 03 · Exudyn model: notebooks/03_exudyn_model.ipynb
      - 04 · Benchmark an engine: notebooks/04_benchmark_an_engine.ipynb
      - 05 · Explore with sliders: notebooks/05_explore_parameters.ipynb
  - API reference:
      - api/boomdeploy.md
      - api/reduced.md
      - api/models.md
      - api/compare.md
