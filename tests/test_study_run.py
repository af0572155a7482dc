"""Studies end to end with the real engines: run, resume after SIGKILL, Dask, reports."""

from __future__ import annotations

import base64
import io
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from uniplan.study import ResultStore, RunOutcome, load_spec, parse_spec, run_study
from uniplan.study.report import write_report
from uniplan.study.reproduce import study_result

TINY = """\
name = "tiny"
trials = 8
spacing = 10_000
max_steps = 300_000
batch = 3
sources = ["pi", "random:seed=3"]

[[worlds]]
name = "grid"
spec = "random:14x12:density=0.2:seed=4"

[[worlds]]
name = "maze"
spec = "maze:4x4:seed=2"
start = "top-left"
goal = "bottom-right"
"""

PLANAR = """\
name = "tiny-planar"
trials = 6
spacing = 10_000
max_steps = 200_000
batch = 4
sources = ["pi"]

[[worlds]]
name = "discs"
spec = "discs:n=5:r=0.05..0.1:seed=2"

[[plans]]
kind = "scale-free"
w = 1.0

[[plans]]
kind = "dynamic"
"""


def _direct_trials(spec, cond):
    """The same trials through the engine's public API, bypassing the study layer."""
    from uniplan.engine import trials
    from uniplan.study.tasks import problem_for

    offsets = [spec.offset_of(i) for i in range(1, spec.trials + 1)]
    return trials(problem_for(cond.world), cond.source, max_steps=spec.max_steps, offsets=offsets)


def test_tiny_discrete_study_end_to_end(tmp_path):
    spec = parse_spec(TINY)
    seen = []
    run = run_study(spec, tmp_path / "t.sqlite", progress=False, on_task=seen.append)
    assert run.outcome is RunOutcome.COMPLETE and run.n_done == run.n_new == 32
    assert [len(r.rows) for r in seen] == [3, 3, 2] * 4  # batches of 3 per condition
    with ResultStore(tmp_path / "t.sqlite", spec) as store:
        for cond in spec.conditions:
            rows = store.rows(cond.index)
            direct = _direct_trials(spec, cond)
            assert [r.offset for r in rows] == direct.offsets.tolist()
            assert [r.steps if r.reached else -1 for r in rows] == direct.steps.tolist()
            assert [r.visited for r in rows] == direct.visited.tolist()
        again = run_study(spec, tmp_path / "t.sqlite", progress=False)
        assert again.n_new == 0 and again.n_done == 32  # nothing recomputed


def test_tiny_planar_study(tmp_path):
    spec = parse_spec(PLANAR)
    run = run_study(spec, tmp_path / "p.sqlite", progress=False)
    assert run.n_done == 12
    with ResultStore(tmp_path / "p.sqlite", spec) as store:
        result = study_result(store)
        assert [s.plan for s in result.stats] == ["scale-free:w=1", "dynamic"]
        # the drawn typical run is a stored trial re-run: its caption quotes the stored steps
        typical = result.figures[0]
        steps = sorted(r.steps for r in store.rows(0) if r.reached)
        assert f"in {steps[(len(steps) - 1) // 2]:,} steps" in typical.caption


def _wait_for_rows(db: Path, n: int, proc: subprocess.Popen, timeout: float = 120.0) -> int:
    import sqlite3

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and proc.poll() is None:
        if db.exists():
            try:
                con = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=1)
                count = con.execute("SELECT COUNT(*) FROM trials").fetchone()[0]
                con.close()
                if count >= n:
                    return count
            except sqlite3.Error:
                pass
        time.sleep(0.02)
    raise AssertionError("the study subprocess did not store trials in time")


KILL = """\
name = "kill-me"
trials = 48
spacing = 5_000
max_steps = 200_000
batch = 1
sources = ["pi"]

[[worlds]]
spec = "random:16x16:density=0.2:seed=5"
"""


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM])
def test_resume_after_kill_is_bit_identical(tmp_path, sig):
    spec_file = tmp_path / "kill.toml"
    spec_file.write_text(KILL)
    db = tmp_path / "killed.sqlite"
    cmd = [sys.executable, "-m", "uniplan", "study", "run", str(spec_file), "--db", str(db),
           "--no-progress"]  # fmt: skip
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=os.environ)
    try:
        _wait_for_rows(db, 4, proc)
        os.kill(proc.pid, sig)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    with ResultStore(db, load_spec(spec_file)) as store:
        stored = store.count()
    assert 4 <= stored < 48, "the kill must land mid-study"
    if sig == signal.SIGTERM:
        assert proc.returncode == 130 and b"run the same command again" in err
    resumed = run_study(load_spec(spec_file), db, progress=False)
    assert resumed.n_new == 48 - stored and resumed.n_done == 48  # nothing lost or redone
    clean = run_study(load_spec(spec_file), tmp_path / "clean.sqlite", progress=False)
    assert clean.n_done == 48
    with (
        ResultStore(db, load_spec(spec_file)) as a,
        ResultStore(tmp_path / "clean.sqlite", load_spec(spec_file)) as b,
    ):
        assert a.table() == b.table()


def test_dask_local_cluster_equals_local(tmp_path):
    distributed = pytest.importorskip("distributed")
    spec = parse_spec(TINY)
    local = run_study(spec, tmp_path / "local.sqlite", progress=False)
    with (
        distributed.LocalCluster(
            n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        remote = run_study(spec, tmp_path / "dask.sqlite", client=client, progress=False)
    assert remote.executor == "dask" and remote.n_done == local.n_done == 32
    with (
        ResultStore(tmp_path / "local.sqlite", spec) as a,
        ResultStore(tmp_path / "dask.sqlite", spec) as b,
    ):
        assert a.table() == b.table()


def _embedded_pngs(page: str) -> list[bytes]:
    return [base64.b64decode(m) for m in re.findall(r'src="data:image/png;base64,([^"]+)"', page)]


def test_report_is_self_contained_and_figures_decode(tmp_path):
    from PIL import Image

    spec = parse_spec(TINY)
    run_study(spec, tmp_path / "t.sqlite", progress=False)
    with ResultStore(tmp_path / "t.sqlite", spec) as store:
        paths = write_report(tmp_path / "rep", [study_result(store)], title="tiny",
                             trial_tables=[store.table()])  # fmt: skip
    page = paths.html.read_text()
    assert "<img" in page and 'src="figures/' not in page  # nothing outside the file
    images = _embedded_pngs(page)
    assert len(images) == 4  # two worlds: a typical run and an ECDF each
    for png in images:
        with Image.open(io.BytesIO(png)) as im:
            im.verify()
    md = paths.markdown.read_text()
    assert (
        "(figures/tiny-maze-typical.png)" in md
        and (tmp_path / "rep/figures/tiny-maze-typical.png").exists()
    )
    assert len(paths.trials_csv.read_text().splitlines()) == 1 + 32


def test_a_new_report_removes_only_the_figures_its_predecessor_wrote(tmp_path):
    spec = parse_spec(TINY)
    run_study(spec, tmp_path / "t.sqlite", progress=False)
    figures = tmp_path / "rep" / "figures"
    figures.mkdir(parents=True)
    (figures / "mine.png").write_bytes(b"a file of the user")
    with ResultStore(tmp_path / "t.sqlite", spec) as store:
        result = study_result(store)
        write_report(tmp_path / "rep", [result], title="tiny")
        written = sorted(p.name for p in figures.glob("*.png"))
        assert "tiny-maze-typical.png" in written and len(written) == 5
        result.figures = result.figures[:1]  # a later run with fewer figures
        write_report(tmp_path / "rep", [result], title="tiny")
    left = sorted(p.name for p in figures.glob("*.png"))
    assert left == sorted(["mine.png", f"{result.figures[0].stem}.png"])
    assert (figures / "mine.png").read_bytes() == b"a file of the user"


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser") or "/usr/bin/chromium"


@pytest.mark.skipif(not os.path.exists(CHROMIUM), reason="headless Chromium not installed")
def test_report_opens_in_headless_chromium(tmp_path):
    spec = parse_spec(TINY)
    run_study(spec, tmp_path / "t.sqlite", progress=False)
    with ResultStore(tmp_path / "t.sqlite", spec) as store:
        paths = write_report(tmp_path / "rep", [study_result(store)], title="tiny")
    probe = tmp_path / "probe.html"
    # the report inside an iframe-free probe: count images that decoded (naturalWidth > 0)
    page = paths.html.read_text().replace(
        "</body>",
        "<script>window.onload=()=>{const ok=[...document.images].filter("
        "i=>i.complete&&i.naturalWidth>0).length;document.title='loaded:'+ok+'/'"
        "+document.images.length;}</script></body>",
    )
    probe.write_text(page)
    out = subprocess.run(
        [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--dump-dom",
         probe.as_uri()],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    n_images = page.count("<img ")
    assert n_images >= 2, "the tiny report should show its figures"
    assert f"<title>loaded:{n_images}/{n_images}</title>" in out.stdout, out.stderr[-2000:]


def test_steps_are_stored_as_exact_integers(tmp_path):
    spec = parse_spec(TINY)
    run_study(spec, tmp_path / "t.sqlite", progress=False)
    with ResultStore(tmp_path / "t.sqlite", spec) as store:
        steps = np.array([r.steps for r in store.rows() if r.reached])
    assert steps.dtype.kind == "i" and (steps > 0).all()


INTERRUPT = """\
name = "interrupt-me"
trials = 40
spacing = 5_000
max_steps = 20_000_000
batch = 40
sources = ["pi"]

[[worlds]]
spec = "maze:50x50:seed=1"
"""


def _interrupted_run(spec, db, delay):
    def interrupt(signum, frame):
        raise KeyboardInterrupt

    old = signal.signal(signal.SIGALRM, interrupt)
    try:
        signal.setitimer(signal.ITIMER_REAL, delay)
        return run_study(spec, db, progress=False)
    except KeyboardInterrupt:  # landed while the store was being opened: nothing ran yet
        return None
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def test_ctrl_c_inside_a_batch_keeps_its_finished_trials(tmp_path):
    """A real Ctrl-C (SIGALRM raising KeyboardInterrupt) lands inside the engine's batch;
    the trials of that batch that had finished are stored, and resuming completes it."""
    spec = parse_spec(INTERRUPT)
    clean_db = tmp_path / "clean.sqlite"
    run_study(spec, tmp_path / "warm.sqlite", progress=False)  # warms the JIT and the digits
    began = time.perf_counter()
    run_study(spec, clean_db, progress=False)
    duration = time.perf_counter() - began  # interrupts land at fractions of a warm run
    with ResultStore(clean_db, spec) as store:
        clean = store.table()
    for k, fraction in enumerate((0.3, 0.5, 0.2, 0.6, 0.4, 0.7, 0.15)):
        db = tmp_path / f"cut{k}.sqlite"
        first = _interrupted_run(spec, db, fraction * duration)
        if first is None:
            continue
        if first.outcome is RunOutcome.INTERRUPTED and 0 < first.n_done < 40:
            break
    else:
        pytest.skip("no interrupt landed while only part of the batch had finished")
    with ResultStore(db, spec) as store:
        partial = store.table()
    assert first.n_done == len(partial)
    assert all(row in clean for row in partial)  # the finished trials, exactly
    resumed = run_study(spec, db, progress=False)
    assert resumed.n_new == 40 - len(partial)
    with ResultStore(db, spec) as store:
        assert store.table() == clean


def test_process_pool_equals_in_process(tmp_path):
    spec = parse_spec(TINY)
    a = run_study(spec, tmp_path / "a.sqlite", progress=False)
    b = run_study(spec, tmp_path / "b.sqlite", progress=False, workers=2)
    assert b.executor == "processes" and a.n_done == b.n_done == 32
    with (
        ResultStore(tmp_path / "a.sqlite", spec) as x,
        ResultStore(tmp_path / "b.sqlite", spec) as y,
    ):
        assert x.table() == y.table()


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (
            'start = "top-left"\ngoal_radius = 1.5',
            "world 'maze': goal_radius: applies to continuous worlds only",
        ),
        ("start = [0, 0]", "world 'maze': start (0,0) is blocked"),
    ],
)
def test_bad_discrete_world_is_refused_naming_it(tmp_path, edit, message):
    from uniplan.errors import SpecError

    spec = parse_spec(TINY.replace('start = "top-left"', edit))
    with pytest.raises(SpecError) as info:
        run_study(spec, tmp_path / "t.sqlite", progress=False)
    assert message in str(info.value)
