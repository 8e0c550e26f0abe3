"""`vhc completion SHELL`: print a tab-completion script for bash, zsh or tcsh.

The script is generated from vhc's own argparse parser by shtab (an optional extra:
``pip install 'vhdsl[completion]'``), so it always knows every command and option;
file arguments complete to ``*.vh`` files and folders. Install it once, e.g.
``vhc completion bash > ~/.local/share/bash-completion/completions/vhc``
(docs/cli.md has the other shells).
"""

from __future__ import annotations

import sys

from vhdsl.cli import EXIT_FAILURE, EXIT_OK

SHELLS = ["bash", "zsh", "tcsh"]
#: What each shell's completion of a .vh path argument calls (shtab's preamble).
VH_FILES = {"bash": "_shtab_compgen_files_vh", "zsh": "_files -g '*.vh'", "tcsh": "f:*.vh"}
PREAMBLE = {
    "bash": '_shtab_compgen_files_vh() {\n  compgen -d -- "$1"\n  compgen -f -X \'!*.vh\' -- "$1"\n}\n',
}


def register(sub) -> None:
    completion = sub.add_parser(
        "completion",
        help="print a shell completion script (bash, zsh, tcsh)",
        description="Print a tab-completion script for vhc. Needs shtab: pip install 'vhdsl[completion]'.",
        epilog="bash: vhc completion bash > ~/.local/share/bash-completion/completions/vhc; "
        "zsh: vhc completion zsh > \"${fpath[1]}/_vhc\"; tcsh: vhc completion tcsh >> ~/.tcshrc",
    )
    completion.add_argument("shell", choices=SHELLS, metavar="SHELL", help="bash, zsh or tcsh")
    completion.set_defaults(handler=run)


def run(args) -> int:
    try:
        import shtab
    except ImportError:
        sys.stderr.write(
            "error[VH902]: `vhc completion` needs shtab, which is not installed\n"
            "  = help: pip install 'vhdsl[completion]' (or pip install shtab)\n"
        )
        return EXIT_FAILURE
    from vhdsl.cli import build_parser

    parser = build_parser()
    _mark_vh_paths(parser, {"bash": VH_FILES["bash"], "zsh": VH_FILES["zsh"], "tcsh": VH_FILES["tcsh"]})
    sys.stdout.write(shtab.complete(parser, shell=args.shell, preamble=PREAMBLE))
    return EXIT_OK


def _mark_vh_paths(parser, complete: dict) -> None:
    """Every positional FILE/PATH argument of every command completes to .vh files."""
    import argparse

    for action in parser._actions:  # argparse keeps subparsers only here
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                _mark_vh_paths(sub, complete)
        elif not action.option_strings and action.metavar in ("FILE", "PATH"):
            action.complete = complete
