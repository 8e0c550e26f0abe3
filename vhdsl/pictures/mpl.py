"""matplotlib, loaded for drawing files: the Agg backend (no display), and settings
that make the output byte-identical from run to run (SVG ids from a fixed salt, no
dates in SVG, PDF or PNG metadata).

matplotlib is the optional extra ``vhdsl[plot]``; without it :func:`pyplot` raises
:class:`MissingExtra`, which the commands report as VH940.
"""

from __future__ import annotations

FORMATS = {".png": "png", ".svg": "svg", ".pdf": "pdf"}
# What each format's writer stamps by default and must not: the date, and (PNG, PDF)
# the version of matplotlib, so that an upgrade alone does not change a golden file.
METADATA = {
    "svg": {"Date": None, "Creator": None},
    "pdf": {"CreationDate": None, "ModDate": None, "Creator": None, "Producer": None},
    "png": {"Software": None},
}
DPI = 100


class MissingExtra(ImportError):
    """matplotlib (or Pillow, for .gif) is not installed: ``what`` names it."""

    def __init__(self, what: str):
        super().__init__(what)
        self.what = what


def pyplot():
    """matplotlib.pyplot on Agg with deterministic settings."""
    try:
        import matplotlib
    except ImportError:
        raise MissingExtra("matplotlib") from None
    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    matplotlib.rcParams.update(
        {
            "svg.hashsalt": "vhdsl",  # ids in SVG from this salt, not from random numbers
            "svg.fonttype": "path",  # text as paths: no font needed to view the file
            "path.simplify": False,  # every sample is drawn (tests read them back)
            "font.family": "DejaVu Sans",  # shipped with matplotlib: the same glyphs everywhere
            "font.size": 9,
            "axes.spines.top": False,
            "axes.spines.right": False,
        }
    )
    return plt


def save(figure, path: str, fmt: str) -> bytes:
    """The figure's bytes in ``fmt`` (png | svg | pdf), deterministic; the figure is
    closed afterwards (pyplot keeps every open figure alive)."""
    import io

    import matplotlib.pyplot as plt

    buffer = io.BytesIO()
    try:
        figure.savefig(buffer, format=fmt, dpi=DPI, metadata=METADATA[fmt])
    finally:
        plt.close(figure)
    return buffer.getvalue()
