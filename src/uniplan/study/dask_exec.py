"""Execute study tasks on a Dask distributed cluster (``--scheduler ADDRESS``).

Every task is submitted as one future running :func:`uniplan.study.tasks.run_task` on a
worker; results come back to this process as they finish and are committed to the store
here (workers never touch the database). Workers need uniplan installed, and the digit
cache is per machine. Dask is imported only when this module is used.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from uniplan.errors import InputError
from uniplan.study.tasks import Task, TaskResult, run_task

__all__ = ["run_on_dask"]


def run_on_dask(
    tasks: list[Task], scheduler: str | None = None, client: Any = None
) -> Iterator[TaskResult]:
    """Yield each task's result as it finishes on the cluster.

    Parameters
    ----------
    tasks : the batches to run.
    scheduler : address such as ``tcp://10.0.0.5:8786`` (ignored when ``client`` is given).
    client : an existing ``distributed.Client`` (e.g. on a ``LocalCluster``).
    """
    try:
        from distributed import Client, as_completed
    except ImportError:
        msg = "--scheduler needs dask.distributed: pip install 'uniplan[dask]'"
        raise InputError(msg) from None
    own = client is None
    if own:
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(f"cannot reach the Dask scheduler at {scheduler!r}: {exc}") from None
    futures = [client.submit(run_task, task, pure=False) for task in tasks]
    try:
        for future in as_completed(futures):
            yield future.result()
    finally:
        for future in futures:
            if not future.done():
                future.cancel()
        if own:
            client.close()
