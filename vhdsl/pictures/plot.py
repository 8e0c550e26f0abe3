"""`vhc plot`: draw :class:`~vhdsl.pictures.curves.Panel` s with matplotlib, one
axes per panel, stacked over a shared time axis.

What the reader sees, per panel: the allowed range as a light band (the limits), the
sampled curve, the keys as points on it, and the samples that leave the limits as
points in a warning colour (a B-spline can overshoot keys that are inside them).
"""

from __future__ import annotations

from vhdsl.pictures import mpl

CURVE_COLORS = ("#1f5fa8", "#2e8540", "#b5651d")  # x, y, z (or the one DOF curve)
LIMIT_BAND = "#d9e4f2"
WARNING = "#d62728"
PANEL_HEIGHT = 1.7  # inches
WIDTH = 7.5


def draw(panels, title: str):
    """A matplotlib Figure of ``panels`` (a list), titled ``title``. Each axes has a
    ``gid`` "panel:<title>" and its artists gids "curve:<label>", "keys:<label>",
    "outside", "limits" so that tests (and SVG readers) can find them."""
    plt = mpl.pyplot()
    n = max(len(panels), 1)
    figure, axes = plt.subplots(n, 1, figsize=(WIDTH, 0.6 + PANEL_HEIGHT * n), sharex=True, squeeze=False)
    figure.suptitle(title)
    for ax, panel in zip(axes[:, 0], panels):
        ax.set_gid(f"panel:{panel.title}")
        if panel.limits is not None:
            lo, hi = panel.limits
            low = lo if lo > -float("inf") else min(panel.values.min(), hi) - 1.0
            high = hi if hi < float("inf") else max(panel.values.max(), lo) + 1.0
            band = ax.axhspan(low, high, color=LIMIT_BAND, zorder=0, lw=0)
            band.set_gid("limits")
        for c, label in enumerate(panel.labels):
            color = CURVE_COLORS[c % len(CURVE_COLORS)]
            name = label if len(panel.labels) > 1 else None
            (line,) = ax.plot(panel.times, panel.values[:, c], color=color, lw=1.3, label=name, zorder=2)
            line.set_gid(f"curve:{label}")
            if len(panel.key_times):
                keys = ax.scatter(panel.key_times, panel.key_values[:, c], s=16, color=color, edgecolors="white", linewidths=0.6, zorder=4)
                keys.set_gid(f"keys:{label}")
        if panel.outside.any():
            bad = ax.scatter(panel.times[panel.outside], panel.values[panel.outside, 0], s=7, color=WARNING, zorder=3, label="outside limits")
            bad.set_gid("outside")
        ax.set_ylabel(panel.unit)
        ax.set_title(panel.title, loc="left", fontsize=9)
        if len(panel.labels) > 1 or panel.outside.any():
            ax.legend(loc="upper right", fontsize=7, frameon=False, ncol=4)
        ax.grid(True, color="#e6e6e6", lw=0.6, zorder=1)
    axes[-1, 0].set_xlabel("time (s)")
    # Fixed margins in inches instead of tight_layout, which measures every label
    # and costs seconds for a few dozen panels.
    height = figure.get_figheight()
    figure.subplots_adjust(left=0.9 / WIDTH, right=1 - 0.2 / WIDTH, top=1 - 0.65 / height, bottom=0.5 / height, hspace=0.45)
    return figure
