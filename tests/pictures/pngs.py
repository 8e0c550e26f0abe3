"""Reading PNGs back in tests (Pillow, from the `test` extra)."""

from __future__ import annotations

import numpy as np


def png_stats(path) -> dict:
    """``distinct`` colours, ``ink`` the fraction of pixels that differ from the
    most common (background) colour, ``size`` (w, h), and the ``pixels`` array."""
    from PIL import Image

    pixels = np.asarray(Image.open(path).convert("RGB"))
    flat = pixels.reshape(-1, 3)
    colours, counts = np.unique(flat, axis=0, return_counts=True)
    background = colours[counts.argmax()]
    ink = float((flat != background).any(axis=1).mean())
    return {"distinct": len(colours), "ink": ink, "size": (pixels.shape[1], pixels.shape[0]), "pixels": pixels}
