"""Frames of the Gymnasium environments: readable RGB images and the ``human`` window.

``rgb_array`` frames are at least :data:`FRAME_PIXELS` pixels on their longer side, with
the robot as a red disc and the goal in green, large enough to see at a glance (a grid's
cells are drawn as squares of whole pixels; a continuous world is sampled on a raster of
the plane through the robot). ``human`` shows the same frame in a matplotlib window (no
extra dependency), redrawn after every ``reset`` and ``step`` as MiniGrid does; without
a display (a non-interactive matplotlib backend) the figure is still drawn, only not shown.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = [
    "FRAME_PIXELS",
    "RENDER_MODES",
    "HumanWindow",
    "check_render_mode",
    "mark_robot",
    "upscale",
]

FRAME_PIXELS = 384
RENDER_MODES = ("ansi", "rgb_array", "human")
ROBOT_RGB = np.array([220, 40, 40], np.uint8)


def check_render_mode(mode: str | None) -> str | None:
    """``mode`` if it is None or one of :data:`RENDER_MODES`, else a one-line InputError."""
    from uniplan.errors import InputError

    if mode is not None and mode not in RENDER_MODES:
        raise InputError(f"render_mode: expected one of {', '.join(RENDER_MODES)}, got {mode!r}")
    return mode


def mark_robot(image: np.ndarray, row: float, col: float) -> np.ndarray:
    """Draw the robot as a red disc centred at pixel (row, col), radius 1.5% of the frame
    (at least 3 pixels), onto a copy of ``image``."""
    out = image.copy()
    radius = max(3.0, 0.015 * max(out.shape[:2]))
    rr, cc = np.ogrid[: out.shape[0], : out.shape[1]]
    out[(rr - row) ** 2 + (cc - col) ** 2 <= radius**2] = ROBOT_RGB
    return out


def upscale(image: np.ndarray, minimum: int = FRAME_PIXELS) -> tuple[np.ndarray, int]:
    """``image`` with each pixel repeated k x k times, k the smallest whole factor making
    its longer side at least ``minimum`` (k >= 1); returns (image, k)."""
    k = max(1, -(-minimum // max(image.shape[:2])))
    return np.kron(image, np.ones((k, k, 1), dtype=np.uint8)), k


class HumanWindow:
    """A matplotlib figure that shows the environment's frames (``render_mode="human"``)."""

    def __init__(self, title: str, fps: float) -> None:
        import matplotlib.pyplot as plt

        self._plt = plt
        self.figure, self.axes = plt.subplots(figsize=(5, 5))
        self.axes.set_axis_off()
        self.figure.canvas.manager.set_window_title(title) if self.figure.canvas.manager else None
        self.image: Any = None
        self.pause = 1.0 / fps

    def show(self, frame: np.ndarray) -> None:
        """Draw ``frame`` (H x W x 3, uint8) and let the window event loop run."""
        if self.image is None:
            self.image = self.axes.imshow(frame, interpolation="nearest")
        else:
            self.image.set_data(frame)
        self.figure.canvas.draw_idle()
        if self._plt.get_backend().lower() not in ("agg", "pdf", "svg", "ps", "cairo"):
            self._plt.pause(self.pause)

    def close(self) -> None:
        """Close the figure."""
        self._plt.close(self.figure)


class HumanRendering:
    """The ``human`` mode of an environment with ``render_mode``, ``world``, ``metadata``,
    ``_window`` and ``_frame(mode)``: :meth:`_show` after every reset and step."""

    def _show(self) -> None:
        if self.render_mode == "human":
            if self._window is None:
                self._window = HumanWindow(
                    f"uniplan: {self.world.name}", self.metadata["render_fps"]
                )
            self._window.show(self._frame("rgb_array"))

    def close(self) -> None:
        """Close the ``human`` window, if one is open."""
        if self._window is not None:
            self._window.close()
            self._window = None
