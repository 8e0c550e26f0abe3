# pre-commit hooks for vhdsl: format and lint .vh skeletons and motions before they are committed.
# Use from another repository's .pre-commit-config.yaml:
#
#   repos:
#     - repo: <this repository's URL>
#       rev: <a tag or commit>
#       hooks:
#         - id: vhc-fmt       # rewrites files in the canonical layout (the commit then fails once, as with ruff-format)
#         - id: vhc-lint
#           # args: [--strict]
#
# Both are serial: vhc lint starts its own worker processes for large runs (-j), and
# vhc fmt is fast enough that splitting it across processes costs more than it saves.
- id: vhc-fmt
  name: vhc fmt
  description: Rewrite .vh files in vhdsl's canonical layout.
  entry: vhc fmt
  language: python
  files: \.vh$
  types: [file]
  require_serial: true
- id: vhc-lint
  name: vhc lint
  description: Check .vh files and run the vhdsl lint rules (anthropometry, kinematics, motion, style).
  entry: vhc lint --format concise
  language: python
  files: \.vh$
  types: [file]
  require_serial: true
