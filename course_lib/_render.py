"""Fast PNG frames of an Agg figure, for explorers that redraw on every slider move.

``fig.savefig(buf, format="png")`` on a figure with constrained layout draws the figure twice
(once to lay it out, once to render) and compresses the PNG at zlib level 6. For a widget
frame that is most of the update's cost. Two changes give the same pixels about 3-4x faster
(measured by ``benchmarks/run.py``):

* :func:`freeze_layout` after the first frame: the axes keep the positions constrained layout
  gave them (the artists move, the axes, limits and labels do not), so later frames skip the
  layout pass. It also stops a jitter: constrained layout does not settle, two savefig calls
  in a row on this package's arm explorer differ in about 2,900 pixels (the axes move by a
  fraction of a pixel); with the layout frozen, the same pose gives the same frame;
* :func:`png_bytes`: one ``canvas.draw()`` and the RGBA buffer written by Pillow at
  ``compress_level=1`` (a few kB larger).

>>> from matplotlib.figure import Figure
>>> from matplotlib.backends.backend_agg import FigureCanvasAgg
>>> fig = Figure(figsize=(2, 2), dpi=50, layout="constrained"); _ = FigureCanvasAgg(fig)
>>> _ = fig.add_subplot().plot([0, 1], [0, 1])
>>> png = png_bytes(fig); png[:8] == b"\\x89PNG\\r\\n\\x1a\\n"
True
>>> freeze_layout(fig); type(fig.get_layout_engine()).__name__
'PlaceHolderLayoutEngine'
>>> png_bytes(fig) == png_bytes(fig)  # the same frame twice
True
"""
from __future__ import annotations

import io

__all__ = ["freeze_layout", "png_bytes", "png_from_canvas"]


def freeze_layout(fig):
    """Lay ``fig`` out once more if needed, then keep those axes positions for later draws."""
    from matplotlib.layout_engine import PlaceHolderLayoutEngine

    engine = fig.get_layout_engine()
    if engine is not None and not isinstance(engine, PlaceHolderLayoutEngine):
        fig.canvas.draw()  # positions from the current layout engine
        fig.set_layout_engine("none")


def png_bytes(fig, compress_level=1):
    """The figure as PNG bytes from one draw (no Software metadata, so bytes are stable)."""
    fig.canvas.draw()
    return png_from_canvas(fig.canvas, compress_level)


def png_from_canvas(canvas, compress_level=1):
    """What the Agg canvas holds now (after a draw or a blit), as PNG bytes."""
    from PIL import Image

    w, h = canvas.get_width_height(physical=True)
    img = Image.frombuffer("RGBA", (w, h), canvas.buffer_rgba(), "raw", "RGBA", 0, 1)
    buf = io.BytesIO()
    img.save(buf, format="png", compress_level=compress_level)
    return buf.getvalue()
