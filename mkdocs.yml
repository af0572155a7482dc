# The documentation site: the Markdown pages in docs/ as chapters and an API reference
# generated from the numpydoc docstrings (mkdocstrings). Build: mkdocs build --strict
site_name: uniplan
site_description: "Universal plans: one action sequence, the digits of a normal number, solves every grid and planar planning problem."
docs_dir: docs
site_dir: site
strict: true
theme:
  name: readthedocs
  navigation_depth: 3
exclude_docs: |
  api/_generate.py
  api/_notebook.py
  __pycache__/
  figures/scaling/*.md
hooks:
  - docs/api/_generate.py
  - docs/api/_notebook.py
nav:
  - Home: index.md
  - Conventions: conventions.md
  - Architecture: architecture.md
  - Digits: digits.md
  - Worlds: worlds.md
  - Engine: engine.md
  - Planar worlds: planar.md
  - Worlds of any dimension: spatial.md
  - Motion-primitive lattices: lattice.md
  - Feedback plans: feedback.md
  - Rich but not normal sequences: sequences.md
  - Exact baselines: baselines.md
  - Studies: studies.md
  - Reproducing the paper: reproduction.md
  - Theory tools: theory.md
  - Is the dynamic plan universal?: universality.md
  - Learning short paths: learning.md
  - Bridges: bridges.md
  - Benchmarks: benchmarks.md
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            heading_level: 2
            members_order: source
            filters: ["!^_"]
            show_submodules: false
            merge_init_into_class: true
            show_if_no_docstring: false
            show_signature_annotations: true
            separate_signature: true
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - fenced_code
validation:
  links:
    not_found: warn
    anchors: warn
    absolute_links: info
    unrecognized_links: warn
