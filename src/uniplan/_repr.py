"""Notebook display: objects that Jupyter shows as a picture.

Worlds, problems, run results and trial sets inherit :class:`FigureRepr`, which gives
them ``_repr_png_``: IPython calls it when the object ends a cell and shows the PNG
drawn by the figure layer's one router (:data:`NOTEBOOK_FIGURE` names it as
``"module:function"``, resolved on call, so this bottom layer imports nothing above it
and the core never imports matplotlib). An object that cannot be drawn (a 3-D grid, a
large automaton, a run without a recorded trajectory) returns ``None`` and is shown by
its text repr, as usual.
"""

from __future__ import annotations

import importlib

__all__ = ["NOTEBOOK_FIGURE", "FigureRepr"]

NOTEBOOK_FIGURE = "uniplan.figures.dispatch:png_of"
"""The function ``(obj) -> PNG bytes or None`` that draws an object for a notebook."""


class FigureRepr:
    """Mixin: ``_repr_png_`` draws the object with :mod:`uniplan.figures` (on call)."""

    __slots__ = ()

    def _repr_png_(self) -> bytes | None:
        """PNG bytes of the object's figure for IPython, or None if it cannot be drawn."""
        module, _, name = NOTEBOOK_FIGURE.partition(":")
        return getattr(importlib.import_module(module), name)(self)
