"""One module per `vhc` subcommand.

Each module defines ``register(subparsers)``, which adds its parser and sets
``handler``; the handler imports the heavy stages it needs only when it runs, so that
building the command line stays cheap. :data:`COMMANDS` lists them in help order.
"""

COMMANDS = ["check", "lint", "parse", "compile", "fk", "info", "fmt", "importing", "lsp", "plot", "render", "view", "rule", "completion"]

#: The command each module registers, where the two names differ (``import`` is a
#: Python keyword, so its module is ``importing``).
COMMAND_NAMES = {"importing": "import"}


def module_of(command: str) -> str | None:
    """The module (in :data:`COMMANDS`) that registers the subcommand ``command``, or
    None when no module does."""
    for module in COMMANDS:
        if COMMAND_NAMES.get(module, module) == command:
            return module
    return None
