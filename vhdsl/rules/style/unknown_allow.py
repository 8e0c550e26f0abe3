"""VH504 style.unknown-allow: a selector in an inline allow that names no code. The
runner reports it (:func:`vhdsl.rules.runner.suppression_findings`); this class carries
the code and its documentation."""

from __future__ import annotations

from vhdsl.diagnostics.model import Severity
from vhdsl.rules.base import Rule


class UnknownAllow(Rule):
    """An inline allow that names no code.

    ## What it does
    Reports a selector in a `// vhc: allow …` comment that looks like a code, a code
    prefix or a dotted name but matches no code vhc has (`VH2O3` with a letter O,
    `anthropometry.range-of-movement`).

    ## Why
    A misspelt selector suppresses nothing, so the finding it was meant for is still
    reported — or, worse, the author believes a rule is switched off that is not.

    ## Example
    ```vh
    dof rx [-5 deg, 170 deg]   // vhc: allow VH2O3
    ```

    ## Fix
    Write the code as `vhc lint` prints it (`vhc rule CODE` shows a code's
    documentation), or a group name: `anthropometry`, `kinematics`, `motion`, `style`.
    """

    code = "VH504"
    name = "style.unknown-allow"
    severity = Severity.WARNING
    summary = "an inline allow that names no code"

    def check(self, ctx):
        return ()
