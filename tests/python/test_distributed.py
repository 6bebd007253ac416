"""A campaign on a Dask cluster of two worker processes (``LocalCluster(processes=True)``)
gives exactly the archive and log of the same campaign run locally; with a run directory,
exactly the run directory of ``wsm campaign`` — also when a worker is killed in the middle
of a batch, when the driver is killed and resumed (by either front-end), and when an
evaluation raises on a worker."""

from __future__ import annotations

import logging
import os
import pickle
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import wsm
from conftest import SHORT_B, SMALL_BUDGET, SMALL_MTME, SMALL_SEED, wsm_command

distributed = pytest.importorskip("distributed")

BUDGET, SEED, CHUNK = SMALL_BUDGET, SMALL_SEED, 3


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
        silence_logs=logging.ERROR,
    )
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_dask_campaign_equals_the_local_one(small_scenario, small_campaign, client):
    """small_scenario and small_campaign (conftest): the short scenario without seed
    behaviours, and its campaign of SMALL_MTME, 12 evaluations, seed 7, run locally."""
    remote = wsm.distributed.run_campaign(small_scenario, client, algorithm=SMALL_MTME,
                                          evaluations=BUDGET, seed=SEED, chunk_size=CHUNK)
    local = small_campaign
    a, b = remote.archive, local.archive
    for f in ("height", "bmi", "f_suit", "f_perf", "f_ergo", "eps_p", "eps_r", "parameters",
              "found_at", "genomes"):
        assert np.array_equal(getattr(a, f), getattr(b, f), equal_nan=True), f
    assert list(a.status) == list(b.status)
    assert list(a.termination) == list(b.termination)
    for k in local.log:
        assert np.array_equal(remote.log[k], local.log[k], equal_nan=True), k
    assert remote.evaluations == BUDGET and remote.finished
    assert remote.log["batch_evaluations"].tolist() == [4, 4, 4]
    # The evaluations ran on the workers: 3 batches of 4 in chunks of 3 → 6 chunks.
    # (a lambda: pickled by value, the workers cannot import this test module)
    infos = client.run(lambda: __import__("wsm.distributed").distributed._scenario.cache_info())
    calls = {w: i.hits + i.misses for w, i in infos.items()}
    assert len(calls) == 2 and sum(calls.values()) == 6, calls


def test_evaluate_chunk_takes_any_array_like(small_scenario):
    """What a worker runs, called locally with lists and a Fortran-ordered array: the
    inputs go through np.require, and the result pickles."""
    text = small_scenario.to_toml()
    # Stances that put the tall workers into the belt: the first step ends (fast).
    g = np.asfortranarray([[0.028, 0.124, 0.671, 0.647, 0.615, 0.384, 0.997, 0.981, 0.686, 0.65],
                           [0.688, 0.389, 0.135, 0.721, 0.525, 0.31, 0.486, 0.889, 0.934, 0.358]])
    assert not g.flags.c_contiguous
    r = wsm.distributed.evaluate_chunk(text, g, [2, 3])
    assert len(r) == 2 and r.genomes.flags.c_contiguous
    assert r.status.tolist() == ["terminated", "terminated"]
    assert r.termination.tolist() == ["conveyor_collision"] * 2
    assert r.f_suit.tolist() == [2000.0, 2000.0]
    back = pickle.loads(pickle.dumps(r))
    assert np.array_equal(back.f_suit, r.f_suit) and back.termination.tolist() == \
        r.termination.tolist()
    with pytest.raises(ValueError, match="out of range"):
        wsm.distributed.evaluate_chunk(text, g, [4, 0])


# --- run directories (python -m wsm campaign, run_campaign(out_dir=..., resume=...)) ----

#: The run directory files that must be byte-identical to `wsm campaign`'s.
SAME_FILES = ("archive.json", "evaluations.csv", "log.csv", "checkpoint.json",
              "resolved_scenario.toml")
#: Short B (4 morphologies, its seed behaviour first): batch 0 = the 4 seeds, batch 1 = 4
#: candidates of MT-CMA-ME (the scenario's algorithm), a checkpoint after each.
RUN_EVALUATIONS, RUN_SEED = 8, 3


def _cli(*args: str, **kw):
    return subprocess.run([*wsm_command(), *args], capture_output=True, text=True, **kw)


def _python_wsm(*args: str, **kw):
    return subprocess.Popen([sys.executable, "-m", "wsm", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kw)


def _same_run(a: Path, b: Path) -> None:
    for name in SAME_FILES:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


def _wait_for(path: Path, timeout: float = 120.0) -> None:
    end = time.monotonic() + timeout
    while not path.exists():
        assert time.monotonic() < end, f"{path} never appeared"
        time.sleep(0.02)


def _rows(csv: Path) -> int:
    return max(0, len(csv.read_text().splitlines()) - 1)


@pytest.fixture(scope="module")
def reference_run(tmp_path_factory):
    """`wsm campaign` of short B, 8 evaluations, seed 3, on this machine's threads."""
    out = tmp_path_factory.mktemp("cli") / "run"
    r = _cli("campaign", str(SHORT_B), "--evaluations", str(RUN_EVALUATIONS), "--seed",
             str(RUN_SEED), "--out", str(out), "--quiet")
    assert r.returncode == 0, r.stderr
    return out


def test_the_run_directory_is_that_of_wsm_campaign(reference_run, client, tmp_path):
    out = tmp_path / "dask"
    c = wsm.distributed.run_campaign(SHORT_B, client, evaluations=RUN_EVALUATIONS,
                                     seed=RUN_SEED, out_dir=out, chunk_size=1)
    assert c.evaluations == RUN_EVALUATIONS and c.finished
    assert c.log["batch_evaluations"].tolist() == [4, 4]
    _same_run(out, reference_run)
    # The live and final outputs of `wsm campaign` are there too.
    for name in ("report.html", "suitability_map.png"):
        assert (out / name).is_file(), name


def test_a_worker_killed_in_the_middle_of_a_batch_changes_nothing(reference_run, client,
                                                                  tmp_path):
    out = tmp_path / "killed"
    client.wait_for_workers(2)
    pids = client.run(os.getpid)
    victim = sorted(pids.values())[0]
    killed = {}

    def kill_during_the_second_batch():
        _wait_for(out / "checkpoint.json")  # batch 0 told: batch 1 is on the workers
        time.sleep(0.3)
        killed["rows"] = _rows(out / "evaluations.csv")
        os.kill(victim, signal.SIGKILL)

    t = threading.Thread(target=kill_during_the_second_batch)
    t.start()
    c = wsm.distributed.run_campaign(SHORT_B, client, evaluations=RUN_EVALUATIONS,
                                     seed=RUN_SEED, out_dir=out, chunk_size=1)
    t.join()
    assert killed["rows"] == 4, "killed while the second batch was out"
    assert c.log["errors"].tolist() == [0, 0]
    _same_run(out, reference_run)
    client.wait_for_workers(2)
    assert victim not in client.run(os.getpid).values(), "its nanny started a new worker"


def _kill_after_first_batch(p: subprocess.Popen, out: Path, sig: int) -> None:
    _wait_for(out / "checkpoint.json")
    time.sleep(0.3)
    assert p.poll() is None, "still running"
    assert _rows(out / "evaluations.csv") == 4
    os.killpg(p.pid, sig)


def test_the_dask_driver_killed_then_resumed_by_wsm_campaign(reference_run, tmp_path):
    out = tmp_path / "py-killed"
    p = _python_wsm("campaign", str(SHORT_B), "--local-cluster", "2", "--evaluations",
                    str(RUN_EVALUATIONS), "--seed", str(RUN_SEED), "--out", str(out),
                    "--quiet", "--chunk-size", "1", start_new_session=True)
    _kill_after_first_batch(p, out, signal.SIGKILL)  # the driver and its workers
    p.communicate()
    r = _cli("campaign", "--resume", str(out), "--quiet")
    assert r.returncode == 0, r.stderr
    _same_run(out, reference_run)


def test_wsm_campaign_killed_then_resumed_on_dask(reference_run, client, tmp_path):
    out = tmp_path / "cli-killed"
    p = subprocess.Popen([*wsm_command(), "campaign", str(SHORT_B), "--evaluations",
                          str(RUN_EVALUATIONS), "--seed", str(RUN_SEED), "--out", str(out),
                          "--quiet", "--threads", "1"], start_new_session=True,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _kill_after_first_batch(p, out, signal.SIGKILL)
    p.wait()
    c = wsm.distributed.run_campaign(None, client, resume=out, chunk_size=1)
    assert c.evaluations == RUN_EVALUATIONS and c.finished
    _same_run(out, reference_run)


def test_sigterm_stops_the_dask_driver_after_its_batch_and_it_resumes(reference_run,
                                                                      tmp_path):
    out = tmp_path / "py-term"
    p = _python_wsm("campaign", str(SHORT_B), "--local-cluster", "2", "--evaluations",
                    str(RUN_EVALUATIONS), "--seed", str(RUN_SEED), "--out", str(out),
                    "--quiet", "--chunk-size", "1")
    # The run directory is made, the first batch (4 seed evaluations of seconds each) is
    # out: the signal stops the driver after it. (A signal during the last batch stops
    # nothing: the campaign is finished, as with `wsm campaign`.)
    _wait_for(out / "resolved_scenario.toml")
    time.sleep(0.3)
    assert not (out / "checkpoint.json").exists(), "the first batch was over too soon"
    p.send_signal(signal.SIGTERM)  # the driver only: its workers are its business
    _, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    assert f"interrupted after 4 of {RUN_EVALUATIONS} evaluations" in err and "--resume" in err, err
    # It stopped after the batch in progress (the first): the resume does the second.
    r = subprocess.run([sys.executable, "-m", "wsm", "campaign", "--resume", str(out),
                        "--local-cluster", "1", "--quiet"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    _same_run(out, reference_run)
    assert (out / "report.html").is_file()


def test_an_exception_on_a_worker_is_an_evaluation_error(client, tmp_path):
    def failing_on_task_2(text, genomes, tasks, threads):
        if 2 in list(tasks):
            raise RuntimeError("disk full on the worker")
        return __import__("wsm").distributed.evaluate_chunk(text, genomes, tasks, threads)

    out = tmp_path / "errors"
    c = wsm.distributed.run_campaign(SHORT_B, client, evaluations=4, seed=RUN_SEED,
                                     out_dir=out, chunk_size=1, evaluate=failing_on_task_2)
    assert c.log["errors"].tolist() == [1]
    import csv

    with open(out / "evaluations.csv", newline="") as f:
        by_task = {r["task"]: r for r in csv.DictReader(f)}
    assert by_task["2"]["error"] == "worker error: RuntimeError: disk full on the worker"
    assert by_task["2"]["status"] == "terminated"
    assert float(by_task["2"]["f_suit"]) == np.finfo(float).max
    assert all(by_task[t]["error"] == "" for t in ("0", "1", "3"))
    # The other chunks of the batch were evaluated: their rows are real evaluations.
    assert all(float(by_task[t]["simulated"]) > 0 for t in ("0", "1", "3"))
    assert c.archive.f_suit[2] == np.finfo(float).max and c.archive.status[2] == "terminated"


def test_a_lost_scheduler_stops_the_campaign_with_its_checkpoint(reference_run, tmp_path):
    """A scheduler and one worker of their own (`dask scheduler`, `dask worker`): the
    scheduler killed during the second batch → ClusterLost naming the run directory, the
    checkpoint of the first batch kept; `wsm campaign --resume` then ends the campaign as
    if nothing had happened."""
    file = tmp_path / "scheduler.json"
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
    scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler",
                                  "--port", "0", "--no-dashboard", "--scheduler-file",
                                  str(file)], **quiet)
    worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker",
                               "--scheduler-file", str(file), "--nthreads", "1",
                               "--no-dashboard"], **quiet)
    try:
        _wait_for(file, 60)
        c = distributed.Client(scheduler_file=str(file), timeout="30s")
        c.wait_for_workers(1, timeout=60)
        out = tmp_path / "lost"

        def kill_the_scheduler():
            _wait_for(out / "checkpoint.json")
            time.sleep(0.3)
            scheduler.kill()

        t = threading.Thread(target=kill_the_scheduler)
        t.start()
        with pytest.raises(wsm.distributed.ClusterLost) as lost:
            wsm.distributed.run_campaign(SHORT_B, c, evaluations=RUN_EVALUATIONS,
                                         seed=RUN_SEED, out_dir=out, chunk_size=1)
        t.join()
        assert lost.value.out_dir == str(out)
        assert "--resume" in str(lost.value) and "after 4 of 8 evaluations" in str(lost.value)
        c.close(timeout=5)
    finally:
        for p in (worker, scheduler):
            p.kill()
            p.wait()
    assert _rows(out / "evaluations.csv") == 4
    r = _cli("campaign", "--resume", str(out), "--quiet")
    assert r.returncode == 0, r.stderr
    _same_run(out, reference_run)
