"""VH503 style.unused-allow: an inline allow that hides nothing. The runner reports
it after applying a file's suppressions (:func:`vhdsl.rules.runner.suppression_findings`);
this class carries the code and its documentation."""

from __future__ import annotations

from vhdsl.diagnostics.model import Severity
from vhdsl.rules.base import Rule


class UnusedAllow(Rule):
    """An inline allow that suppresses nothing.

    ## What it does
    Reports a `// vhc: allow …` (or `/* vhc: allow … */`) comment none of whose
    selectors matched a finding in the lines it covers, in a run where the rules it
    names ran (a rule left out by `--select` or `ignore` does not make its allows
    unused). ruff's RUF100 does the same for `# noqa`.

    ## Why
    An allow outlives the problem it was written for: once the value is fixed, the
    comment stays, and later hides a new problem of the same kind on that line without
    anyone noticing.

    ## Example
    ```vh
    dof rx [0 deg, 135 deg]   // vhc: allow VH203 (the limit was fixed long ago)
    ```

    ## Fix
    Delete the comment, or the selector that no longer matches.
    """

    code = "VH503"
    name = "style.unused-allow"
    severity = Severity.WARNING
    summary = "an inline allow that suppresses nothing"

    def check(self, ctx):
        return ()
