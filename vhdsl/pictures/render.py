"""`vhc render`: draw :class:`~vhdsl.pictures.figure.Frames` with matplotlib — one
panel per time (a filmstrip), or an animation written frame by frame.

The triangles go into one ``PolyCollection`` per panel in the order
:func:`~vhdsl.pictures.figure.frames` sorted them, far to near; matplotlib draws a
collection's polygons in order, so nearer bones cover farther ones. The floor is
drawn first (the camera is never below it), the centre of mass last, as a ring with
its foot point on the floor.
"""

from __future__ import annotations

import numpy as np

from vhdsl.pictures import mpl

BONE = np.array([0.80, 0.72, 0.56])  # the back ends' bone colour (scene.BONE_COLOR)
BAD = np.array([0.86, 0.12, 0.10])  # a DOF of the bone's joint is outside its limits
FLOOR = "#e9ecef"
FLOOR_EDGE = "#c4c9cf"
COM = "#1f5fa8"
PANEL = 2.4  # inches per panel (width); the height follows the figure's extent
MAX_ANIMATION_FRAMES = 1200  # a GIF keeps every frame in memory while it is written


def colours(frames, n: int) -> np.ndarray:
    """(T, 4) RGBA of frame ``n``'s triangles: bone or warning colour, shaded."""
    base = np.where(frames.bad[n][frames.bone[n]][:, None], BAD, BONE)
    rgb = np.clip(base * frames.shade[n][:, None], 0.0, 1.0)
    return np.concatenate([rgb, np.ones((len(rgb), 1))], axis=1)


def _panel(ax, frames, n: int, title: str | None):
    from matplotlib.collections import PolyCollection
    from matplotlib.patches import Polygon

    floor = Polygon(frames.floor, closed=True, facecolor=FLOOR, edgecolor=FLOOR_EDGE, lw=0.6, zorder=0)
    floor.set_gid("floor")
    ax.add_patch(floor)
    colour = colours(frames, n)
    bones = PolyCollection(frames.polygons[n], facecolors=colour, edgecolors=colour, linewidths=0.2, zorder=1)
    bones.set_gid("bones")
    ax.add_collection(bones)
    if np.isfinite(frames.com[n]).all():
        ax.plot(*np.stack([frames.com[n], frames.com_floor[n]]).T, color=COM, lw=0.6, ls=":", zorder=2)
        (marker,) = ax.plot(*frames.com[n], marker="o", ms=6, mfc="white", mec=COM, mew=1.6, zorder=3)
        marker.set_gid("com")
    x0, x1, y0, y1 = frames.bounds
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_axis_off()
    if title:
        ax.set_title(title, fontsize=8)
    return bones


def filmstrip(frames, titles):
    """A Figure with one panel per frame, all at one scale; each panel's axes has gid
    "frame:<i>", its triangles gid "bones", the COM marker "com", the floor "floor"."""
    plt = mpl.pyplot()
    n = len(titles)
    x0, x1, y0, y1 = frames.bounds
    aspect = (y1 - y0) / max(x1 - x0, 1e-9)
    figure, axes = plt.subplots(1, n, figsize=(PANEL * n, PANEL * aspect + 0.3), squeeze=False)
    for i, ax in enumerate(axes[0]):
        ax.set_gid(f"frame:{i}")
        _panel(ax, frames, i, titles[i])
    figure.subplots_adjust(left=0.02, right=0.98, bottom=0.02, top=1 - 0.3 / figure.get_figheight(), wspace=0.05)
    return figure


def animation_images(frames, titles):
    """Each frame as a PIL image (RGB), drawn on one reused figure."""
    try:
        from PIL import Image
    except ImportError:
        raise mpl.MissingExtra("Pillow") from None
    plt = mpl.pyplot()
    x0, x1, y0, y1 = frames.bounds
    aspect = (y1 - y0) / max(x1 - x0, 1e-9)
    figure, ax = plt.subplots(figsize=(PANEL * 1.4, PANEL * 1.4 * aspect + 0.3))
    figure.subplots_adjust(left=0.02, right=0.98, bottom=0.02, top=1 - 0.3 / figure.get_figheight())
    bones = _panel(ax, frames, 0, titles[0])
    marker = [line for line in ax.lines if line.get_gid() == "com"]
    drop = [line for line in ax.lines if line.get_gid() != "com"]
    for i in range(len(titles)):  # drawing is per frame by nature; the geometry is not
        colour = colours(frames, i)
        bones.set_verts(frames.polygons[i])
        bones.set_facecolors(colour)
        bones.set_edgecolors(colour)
        if marker:
            marker[0].set_data([frames.com[i, 0]], [frames.com[i, 1]])
            drop[0].set_data(*np.stack([frames.com[i], frames.com_floor[i]]).T)
        ax.set_title(titles[i], fontsize=8)
        figure.canvas.draw()
        rgba = np.asarray(figure.canvas.buffer_rgba())
        yield Image.fromarray(rgba[..., :3].copy())
    plt.close(figure)


def gif_bytes(frames, titles, fps: float) -> bytes:
    """An endlessly looping GIF at ``fps`` (each frame's delay rounded to 10 ms, as
    GIF stores it)."""
    import io

    images = [im.quantize(colors=128, method=0, dither=0) for im in animation_images(frames, titles)]
    buffer = io.BytesIO()
    images[0].save(buffer, format="GIF", save_all=True, append_images=images[1:], duration=max(20, round(1000 / fps / 10) * 10), loop=0, optimize=False)
    return buffer.getvalue()


def mp4_bytes(frames, titles, fps: float, path: str) -> bytes:
    """An MP4 through matplotlib's ffmpeg writer; raises LookupError without one."""
    import os
    import tempfile

    plt = mpl.pyplot()
    from matplotlib import animation

    if not animation.writers.is_available("ffmpeg"):
        raise LookupError("ffmpeg")
    x0, x1, y0, y1 = frames.bounds
    aspect = (y1 - y0) / max(x1 - x0, 1e-9)
    figure, ax = plt.subplots(figsize=(PANEL * 1.4, PANEL * 1.4 * aspect + 0.3))
    writer = animation.writers["ffmpeg"](fps=fps)
    with tempfile.TemporaryDirectory() as folder:
        temp = os.path.join(folder, "out.mp4")
        with writer.saving(figure, temp, dpi=mpl.DPI):
            for i in range(len(titles)):
                ax.clear()
                _panel(ax, frames, i, titles[i])
                writer.grab_frame()
        with open(temp, "rb") as f:
            return f.read()
