"""The command line's progress display: the only code in uniplan that draws a bar.

The library reports through callbacks (``progress(done, total)`` in the engine, the
theory tools and the benches; :class:`~uniplan.study.progress.StudyProgress` events in
the study layer); this module turns them into rich bars on stderr. Off a terminal (logs,
pipes) no bar is drawn: rich cannot redraw there and would leave stray lines. A study
then reports one plain line when it finishes, and a failing one prints nothing, so its
error stays the only line. Kept light: rich and stdlib, imported when a bar is drawn.
"""

from __future__ import annotations

from typing import Any

from uniplan.cli._common import bars_enabled, stderr_console

__all__ = ["ProgressBar", "StudyBars", "TrialsBar"]


class ProgressBar:
    """A transient bar fed by ``callback(done, total, *detail)``: label, bar, done/total, time.

    With ``total`` given the bar shows from the start of the ``with`` block (trials: the
    first batch may take a while to compile); without, from the first report, so work
    that fails before reporting (bad input) leaves stderr holding only its error. With
    ``detail`` the first extra argument of a report (the benches pass the map or env
    being run) is shown after the label.
    """

    def __init__(
        self,
        total: int | None = None,
        label: str = "trials",
        enabled: bool = True,
        detail: bool = False,
    ):
        self.label, self.total, self.detail = label, total, detail
        self.enabled = bars_enabled(enabled)
        self._bar: Any = None
        self._task: Any = None

    def _start(self, total: int | None) -> None:
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

        from uniplan.cli._announce import register_display

        self._bar = Progress(
            "{task.description}",
            BarColumn(),
            MofNCompleteColumn(),
            TimeElapsedColumn(),
            console=stderr_console(),
            transient=True,
        )
        self._task = self._bar.add_task(self.label, total=total)
        self._total = total
        self._bar.start()
        register_display(self)

    @property
    def console(self) -> Any:
        """The console the bar draws on (lines printed there appear above it)."""
        return self._bar.console

    def phase(self, text: str | None) -> None:
        """Show one-time work (digits, compiling) as the bar's phase; None ends it."""
        if self._bar is None:
            return
        if text is None:
            self._bar.update(self._task, description=self.label, total=self._total)
        else:  # a pulsing bar, the clock running: the work has no count of its own
            self._bar.update(self._task, description=text)
            for task in self._bar.tasks:  # update(total=None) would keep the total
                if task.id == self._task:
                    task.total = None

    def __enter__(self) -> ProgressBar:
        if self.enabled and self.total is not None:
            self._start(self.total)
        return self

    def __call__(self, done: int, total: int | None = None, *detail: object) -> None:
        """Show ``done`` of ``total`` (the total given at construction, if any, stays)."""
        if not self.enabled:
            return
        if self._bar is None:
            self._start(total if self.total is None else self.total)
        if self.total is None and total is not None:
            self._total = total
        label = f"{self.label} {detail[0]}" if self.detail and detail else self.label
        self._bar.update(self._task, completed=done, total=self._total, description=label)

    def __exit__(self, *exc: object) -> None:
        from uniplan.cli._announce import unregister_display

        if self._bar is not None:
            unregister_display(self)
            self._bar.stop()
            self._bar = None


class TrialsBar(ProgressBar):
    """The bar of ``uniplan trials``: ``n`` trials, shown from the start."""

    def __init__(self, n: int, label: str = "trials") -> None:
        super().__init__(n, label)


class StudyBars:
    """Draws the study layer's :class:`~uniplan.study.progress.StudyProgress` events.

    On a terminal: one bar per study (trials stored, M steps/s, elapsed, ETA; kept on
    screen) and one for the OMPL section (runs of the world being compared). Elsewhere:
    ``NAME: done/total trials, S trial-steps in T s`` once per finished study. Use it as
    the ``progress`` of ``run_study``/``reproduce`` inside a ``with`` block (the block's
    end stops a bar left running).
    """

    def __init__(self, enabled: bool = True) -> None:
        self.enabled = enabled
        self.live = bars_enabled(enabled)
        self._bar: Any = None
        self._task: Any = None

    def __enter__(self) -> StudyBars:
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop()

    def __call__(self, event: Any) -> None:
        if not self.enabled:
            return
        if event.stage == "start":
            self._stop()
            if self.live:
                self._open(event)
        elif event.stage == "advance":
            self._update(event)
        else:
            self._stop()
            if not self.live and event.kind == "study" and event.stage == "end":
                stderr_console().print(  # counts, not a rate: a first run's time is mostly JIT
                    f"{event.label}: {event.done:,}/{event.total:,} trials, "
                    f"{event.steps:,} trial-steps in {max(event.seconds, 1e-9):,.1f} s",
                    highlight=False,
                )

    def _open(self, event: Any) -> None:
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )

        if event.kind == "study":
            columns = [
                TextColumn("[bold]{task.description}"),
                BarColumn(),
                MofNCompleteColumn(),
                TextColumn("trials"),
                TextColumn("{task.fields[rate]}"),
                TimeElapsedColumn(),
                TextColumn("ETA"),
                TimeRemainingColumn(),
            ]
        else:
            columns = [
                TextColumn("[bold]OMPL side by side {task.fields[world]}"),
                BarColumn(),
                MofNCompleteColumn(),
                TextColumn("runs"),
            ]
        from uniplan.cli._announce import register_display

        self._bar = Progress(*columns, console=stderr_console(), transient=False)
        self._task = self._bar.add_task(
            event.label, total=event.total, completed=event.done, rate="", world=event.label
        )
        self._label = event.label
        self._bar.start()
        register_display(self)

    @property
    def console(self) -> Any:
        """The console the bars draw on (lines printed there appear above them)."""
        return self._bar.console

    def phase(self, text: str | None) -> None:
        """One-time work (digits, compiling) shown beside the study's name; None ends it."""
        if self._bar is not None:
            label = self._label if text is None else f"{self._label}: {text}"
            self._bar.update(self._task, description=label)

    def _update(self, event: Any) -> None:
        if self._bar is None:
            return
        if event.kind == "study":
            rate = f"{event.steps / max(event.seconds, 1e-9) / 1e6:,.1f} M steps/s"
            self._bar.update(self._task, completed=event.done, rate=rate)
        else:
            self._bar.update(self._task, completed=event.done, total=event.total, world=event.label)

    def _stop(self) -> None:
        from uniplan.cli._announce import unregister_display

        if self._bar is not None:
            unregister_display(self)
            self._bar.stop()
            self._bar = None
