"""One module per `vhc` subcommand.

Each module defines ``register(subparsers)``, which adds its parser and sets
``handler``; the handler imports the heavy stages it needs only when it runs, so that
building the command line stays cheap. :data:`COMMANDS` lists them in help order.
"""

COMMANDS = ["check", "lint", "parse", "compile", "fk", "info", "fmt", "importing", "lsp", "plot", "render", "view", "rule", "completion"]
