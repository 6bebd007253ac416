"""The Python API of issue #6: scenarios, evaluate / evaluate_batch, run_campaign, the
ask/tell optimisers, plots and the example script, against the installed wheel.

Real simulations are slow (≈ 4 s for the 10 s activity of scenario B), so campaigns run on
the short scenario of conftest.py (a 3.4 s activity on a 2 × 2 grid) with 12 evaluations,
and each expensive result is computed once per module (the campaign compared against, once
per session).
"""

from __future__ import annotations

import json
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
from conftest import SMALL_BUDGET, SMALL_MTME, SMALL_SEED, wsm_command

ROOT = Path(__file__).resolve().parents[2]
SCENARIO_B = ROOT / "assets" / "scenario_b.toml"

#: The parameter set measured to meet C_perf at (1.75 m, BMI 24) on scenario B.
KNOWN_GOOD = dict(
    posture_gain=250, hand_gain=6000, torque_weight=1, feet_x_root=0.25, feet_y_root=0.35,
    com_x_ref=0.2, torso_posture_weight=1, legs_posture_weight=10,
)
BUDGET, SEED = SMALL_BUDGET, SMALL_SEED
CLI_SEED = 3

REBA_FIELDS = ("reba_peak", "reba_mean", "reba_continuous_peak", "reba_continuous_mean")
ARCHIVE_FIELDS = ("height", "bmi", "f_suit", "f_perf", "f_ergo", "eps_p", "eps_r",
                  *REBA_FIELDS, "parameters", "found_at", "genomes")


# ----------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="module")
def scenario_b():
    return wsm.Scenario.from_toml(SCENARIO_B)


@pytest.fixture(scope="module")
def known_good(scenario_b, tmp_path_factory):
    """One real evaluation with the known-good parameters, recorded."""
    path = tmp_path_factory.mktemp("eval") / "run.mcap"
    return wsm.evaluate(scenario_b, 1.75, 24.0, KNOWN_GOOD, record=path)


@pytest.fixture(scope="module")
def reference(small_campaign):
    """``run_campaign`` with SMALL_MTME on the small scenario, in memory (conftest)."""
    return small_campaign


@pytest.fixture(scope="module")
def cli_and_python_runs(small_scenario, tmp_path_factory):
    """The same campaign (MTME, 12 evaluations, seed 3) by the CLI and by
    ``run_campaign(out_dir=...)``: (cli_dir, py_dir, py_campaign)."""
    base = tmp_path_factory.mktemp("cli")
    scen = base / "small_b.toml"
    scen.write_text(small_scenario.to_toml())
    cli_dir, py_dir = base / "cli", base / "py"
    cmd = [*wsm_command(), "campaign", str(scen), "--algorithm", "mtme", "--evaluations", str(BUDGET), "--seed",
           str(CLI_SEED), "--out", str(cli_dir), "--quiet"]
    subprocess.run(cmd, cwd=ROOT, check=True, timeout=3600, stdout=subprocess.DEVNULL)
    c = wsm.run_campaign(small_scenario, "mtme", BUDGET, CLI_SEED, out_dir=py_dir,
                         progress=False)
    return cli_dir, py_dir, c


def same_values(a, b):
    """Equal arrays, NaN equal to NaN and ∞ to NaN (a run directory stores both as null)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    a = np.where(np.isfinite(a), a, np.nan)
    b = np.where(np.isfinite(b), b, np.nan)
    return a.shape == b.shape and np.array_equal(a, b, equal_nan=True)


def assert_same_campaign(a: wsm.Campaign, b: wsm.Campaign):
    """Bit-identical archives (genomes included) and logs."""
    x, y = a.archive, b.archive
    for f in ARCHIVE_FIELDS:
        assert np.array_equal(getattr(x, f), getattr(y, f), equal_nan=True), f
    assert list(x.status) == list(y.status)
    assert list(x.termination) == list(y.termination)
    la, lb = a.log, b.log
    assert la.keys() == lb.keys()
    for k in la:
        assert np.array_equal(la[k], lb[k], equal_nan=True), k
    assert a.evaluations == b.evaluations


# ---------------------------------------------------------------------------- scenarios


def test_scenario_grid_and_parameter_space(scenario_b, small_scenario):
    m = scenario_b.morphologies
    assert m.shape == (100, 2) and m.dtype == np.float64
    assert m[0].tolist() == [1.5, 16.0] and m[-1].tolist() == [1.95, 34.0]
    assert np.allclose(m[1], [1.5, 18.0]), "heights outer, BMIs inner"
    assert scenario_b.n_tasks == 100 and scenario_b.sex == "male"
    assert small_scenario.morphologies.tolist() == [[1.6, 20.0], [1.6, 28.0], [1.85, 20.0],
                                                    [1.85, 28.0]]
    assert small_scenario.task_index(1.85, 20.0) == 2
    with pytest.raises(ValueError, match="not a morphology"):
        small_scenario.task_index(1.7, 20.0)
    space = scenario_b.parameter_space
    assert list(space.names) == wsm.PARAMETER_NAMES == scenario_b.parameter_names
    assert len(space.names) == 10 and space.bounds.shape == (10, 2)
    i = space.names.index("posture_gain")
    assert space.bounds[i].tolist() == [250.0, 2500.0]
    assert space.bounds[space.names.index("feet_dy")].tolist() == [0.1, 0.6]
    assert np.allclose(space.centre, space.bounds.mean(axis=1))
    g = scenario_b.to_genome({"posture_gain": 250.0, "hand_gain": 10000.0})
    assert g[i] == 0.0 and g[space.names.index("hand_gain")] == 1.0
    assert np.allclose(np.delete(g, [i, 3]), 0.5)
    assert np.allclose(scenario_b.to_physical(g)[[i, 3]], [250.0, 10000.0])
    assert scenario_b.duration == pytest.approx(10.0)
    assert scenario_b.campaign_defaults["algorithm"] == "mt-cma-me"


def test_scenario_round_trips(scenario_b):
    again = wsm.Scenario.from_dict(scenario_b.to_dict())
    assert again == scenario_b and again.to_toml() == scenario_b.to_toml()
    assert wsm.Scenario.from_toml_str(scenario_b.to_toml()) == scenario_b
    assert pickle.loads(pickle.dumps(scenario_b)) == scenario_b
    # Integers where the file has floats, tuples for lists, numpy scalars and arrays.
    d = scenario_b.to_dict()
    d["conveyor"]["length"] = 2
    d["holes"][0]["position"] = np.array([0.8, 0.1, 1.0])
    d["thresholds"]["eps_p"] = np.float64(0.04)
    d["population"]["heights"] = (1.6, 1.7)
    s = wsm.Scenario.from_dict(d)
    assert s.to_dict()["conveyor"]["length"] == 2.0
    assert s.to_dict()["thresholds"]["eps_p"] == 0.04
    assert s.heights.tolist() == [1.6, 1.7]
    small = scenario_b.with_population((1.6, 1.8, 3), [20.0, 30.0])
    assert small.morphologies.shape == (6, 2)
    assert small.heights.tolist() == pytest.approx([1.6, 1.7, 1.8])


def test_scenario_errors_name_the_key(scenario_b, tmp_path):
    d = scenario_b.to_dict()
    d["conveyor"]["depth"] = -1.0
    with pytest.raises(ValueError, match=r"conveyor\.depth"):
        wsm.Scenario.from_dict(d)
    d = scenario_b.to_dict()
    d["conveyor"]["colour"] = "red"
    with pytest.raises(ValueError, match=r"colour.*conveyor|conveyor.*colour"):
        wsm.Scenario.from_dict(d)
    d = scenario_b.to_dict()
    d["population"]["heights"] = {"min": 1.6, "max": 1.8, "count": 0}
    with pytest.raises(ValueError, match="population"):
        wsm.Scenario.from_dict(d)
    d = scenario_b.to_dict()
    d["tool"]["mass"] = None
    with pytest.raises(ValueError, match=r"tool\.mass"):
        wsm.Scenario.from_dict(d)
    d = scenario_b.to_dict()
    del d["conveyor"]
    with pytest.raises(ValueError, match="conveyor"):
        wsm.Scenario.from_dict(d)
    with pytest.raises(ValueError, match="mapping"):
        wsm.Scenario.from_dict([1, 2])
    text = SCENARIO_B.read_text().replace("depth = 0.80", "depth = -0.80")
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    with pytest.raises(ValueError, match=r"bad\.toml:\d+: `conveyor\.depth`"):
        wsm.Scenario.from_toml(bad)
    with pytest.raises(ValueError, match="line"):
        wsm.Scenario.from_toml_str("[conveyor\nfront_x = 0")
    with pytest.raises(FileNotFoundError):
        wsm.Scenario.from_toml(tmp_path / "missing.toml")
    with pytest.raises(ValueError):
        wsm.Scenario.from_toml(42)


# ---------------------------------------------------------------------------- evaluate


def test_evaluate_known_good_meets_c_perf(known_good, scenario_b):
    r = known_good
    assert r.status == "suitable" and r.feasible and r.c_perf
    assert r.termination is None and r.completed
    assert 0.0 < r.eps_p <= 0.05, r.eps_p
    assert 0.0 <= r.eps_r <= 10.0, r.eps_r
    assert r.f_perf == 0.0 and r.f_suit == r.f_ergo and 0.0 < r.f_ergo < 1.0
    assert r.simulated == pytest.approx(scenario_b.duration)
    assert r.steps == 5000 and r.wall_time > 0.0
    for k, v in KNOWN_GOOD.items():
        assert r.parameters[k] == pytest.approx(v, rel=1e-12, abs=1e-12)
    assert r.parameters["feet_dx"] == pytest.approx(0.0, abs=1e-12), "unset: centre"
    assert r.belt_contact_time >= 0.0 and r.belt_peak_force >= 0.0
    assert r.belt_force.shape == r.t.shape and r.belt_force.max() <= r.belt_peak_force


def test_evaluate_reba(known_good, scenario_b):
    """The REBA of the sampled postures: within 1..15, peak at least the mean, the discrete
    peak a whole score, the continuous variant never below the discrete one; the same
    whether or not the series is kept."""
    r = known_good
    assert 1.0 <= r.reba_mean <= r.reba_peak <= 15.0
    assert r.reba_peak == int(r.reba_peak)
    assert 1.0 <= r.reba_continuous_mean <= r.reba_continuous_peak <= 15.0
    assert r.reba_continuous_peak >= r.reba_peak and r.reba_continuous_mean >= r.reba_mean
    again = pickle.loads(pickle.dumps(r))
    assert [getattr(again, f) for f in REBA_FIELDS] == [getattr(r, f) for f in REBA_FIELDS]
    quiet = wsm.evaluate(scenario_b, 1.75, 24.0, KNOWN_GOOD, series=False)
    assert quiet.t is None
    assert [getattr(quiet, f) for f in REBA_FIELDS] == [getattr(r, f) for f in REBA_FIELDS]


def test_evaluate_time_series(known_good):
    r = known_good
    n = r.steps // 5
    assert r.t.shape == (n,) and r.t[0] == 0.0
    assert np.allclose(np.diff(r.t), 0.01)
    assert r.q.shape == (n, 53) and r.tau.shape == (n, 46)
    assert r.tau_normalised.shape == (n, 46) and r.joint_effort.shape == (n, 20)
    assert r.com.shape == (n, 3) and r.lumbar.shape == (n, 3)
    for a in (r.back_flexion, r.com_margin, r.tracking_error):
        assert a.shape == (n,) and a.dtype == np.float64 and np.all(np.isfinite(a))
    assert len(r.dof_names) == 46 and len(r.joint_names) == 20 and len(r.body_names) == 21
    human = wsm.HumanModel(1.75, 24.0)
    assert r.dof_names == human.dof_names
    assert np.allclose(r.tau_normalised * human.tau_max, r.tau, rtol=1e-12, atol=1e-9)
    # The pelvis quaternion stays a unit quaternion; the worker stands (CoM ~ 1 m high).
    assert np.allclose(np.linalg.norm(r.q[:, 3:7], axis=1), 1.0, atol=1e-6)
    assert np.all((r.com[:, 2] > 0.7) & (r.com[:, 2] < 1.3))
    # The hold phases track the holes to within the tolerance.
    assert np.median(r.tracking_error) < 0.05
    # Results pickle exactly (to and from worker processes).
    again = pickle.loads(pickle.dumps(r))
    assert again.f_suit == r.f_suit and again.eps_p == r.eps_p and again.status == r.status
    assert np.array_equal(again.q, r.q) and again.parameters == r.parameters


def test_evaluate_recording(known_good):
    from mcap.reader import make_reader

    path = Path(known_good.recording)
    assert path.is_file() and path.stat().st_size > 10_000
    counts: dict = {}
    with open(path, "rb") as f:
        for _, channel, _ in make_reader(f, validate_crcs=True).iter_messages():
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
    n = len(known_good.t)
    assert counts["/joint_states"] == n and counts["/tf"] == n and counts["/scene"] == 1


def test_evaluate_batch_releases_the_gil_and_matches_evaluate(scenario_b, known_good):
    one = scenario_b.with_population([1.75], [24.0])
    genome = known_good.genome[None, :]
    out = {}

    def work():
        out["r"] = wsm.evaluate_batch(one, genome, [0], threads=1)

    worker = threading.Thread(target=work)
    count = 0
    t0 = time.perf_counter()
    worker.start()
    while worker.is_alive():
        count += 1
    elapsed = time.perf_counter() - t0
    worker.join()
    assert elapsed > 1.0, "a real evaluation takes seconds"
    # A held GIL would let this thread run only at the 5 ms switch interval.
    assert count > 100_000 * elapsed, (count, elapsed)
    r = out["r"]
    assert len(r) == 1 and r.status.tolist() == ["suitable"] and r.feasible.tolist() == [True]
    # The same behaviour, bit for bit.
    assert r.f_suit[0] == known_good.f_suit
    assert r.f_ergo[0] == known_good.f_ergo
    assert r.eps_p[0] == known_good.eps_p and r.eps_r[0] == known_good.eps_r
    assert r.termination.tolist() == [None] and r.error.tolist() == [None]
    assert r.simulated[0] == known_good.simulated
    assert r.belt_contact_time[0] == known_good.belt_contact_time
    assert r.belt_peak_force[0] == known_good.belt_peak_force
    for f in REBA_FIELDS:
        assert getattr(r, f).dtype == np.float64
        assert getattr(r, f)[0] == getattr(known_good, f), f
    assert r.secondary[0] == -known_good.simulated
    # The metadata round trip (what Dask workers send back) keeps them.
    back = pickle.loads(pickle.dumps(r))
    for f in REBA_FIELDS:
        assert np.array_equal(getattr(back, f), getattr(r, f)), f
    assert set(REBA_FIELDS) <= set(r.to_pandas().columns)


def test_bad_input_raises_value_error(small_scenario, tmp_path):
    s = small_scenario
    good = np.full((1, 10), 0.5)
    with pytest.raises(ValueError, match="height"):
        wsm.evaluate(s, -1.0, 24.0)
    with pytest.raises(ValueError):
        wsm.evaluate(s, 1.75, float("nan"))
    with pytest.raises(ValueError, match="numbers"):
        wsm.evaluate(s, "tall", 24.0)
    with pytest.raises(ValueError, match="unknown parameter .posture."):
        wsm.evaluate(s, 1.75, 24.0, {"posture": 300})
    with pytest.raises(ValueError, match="outside its range"):
        wsm.evaluate(s, 1.75, 24.0, {"posture_gain": 100})
    with pytest.raises(ValueError, match=r"shape \(10,\)"):
        wsm.evaluate(s, 1.75, 24.0, np.full(9, 0.5))
    with pytest.raises(ValueError, match="finite"):
        wsm.evaluate(s, 1.75, 24.0, np.r_[np.full(9, 0.5), np.nan])
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        wsm.evaluate(s, 1.75, 24.0, np.full(10, 2.0))
    with pytest.raises(ValueError, match="name=value"):
        wsm.evaluate(s, 1.75, 24.0, "posture_gain:300")
    with pytest.raises(ValueError, match=r"shape \(n, 10\)"):
        wsm.evaluate_batch(s, np.full((2, 9), 0.5), [0, 1])
    with pytest.raises(ValueError, match=r"shape \(n, 10\)"):
        wsm.evaluate_batch(s, np.full(10, 0.5), [0])
    bad = good.copy()
    bad[0, 3] = np.nan
    with pytest.raises(ValueError, match=r"genomes\[0, 3\] = NaN is not finite"):
        wsm.evaluate_batch(s, bad, [0])
    with pytest.raises(ValueError, match=r"tasks\[0\] = 4 is out of range.*4 morphologies"):
        wsm.evaluate_batch(s, good, [4])
    with pytest.raises(ValueError, match="out of range"):
        wsm.evaluate_batch(s, good, [-1])
    with pytest.raises(ValueError, match="integers"):
        wsm.evaluate_batch(s, good, [0.5])
    with pytest.raises(ValueError, match="2 rows but tasks 1"):
        wsm.evaluate_batch(s, np.vstack([good, good]), [0])
    with pytest.raises(ValueError, match="array of numbers"):
        wsm.evaluate_batch(s, [["a"] * 10], [0])
    with pytest.raises(ValueError, match="threads"):
        wsm.evaluate_batch(s, good, [0], threads=0)
    with pytest.raises(ValueError, match="unknown algorithm `simplex`"):
        wsm.run_campaign(s, "simplex", 10, 1, progress=False)
    with pytest.raises(ValueError, match="batch_sizes|unknown field"):
        wsm.optimizers.Optimizer(s, {"algorithm": "mtme", "batch_sizes": 3}, 1, 10)
    with pytest.raises(ValueError, match="evaluations"):
        wsm.run_campaign(s, "mtme", 0, 1, progress=False)
    with pytest.raises(ValueError, match="out_dir"):
        wsm.run_campaign(s, {"algorithm": "mtme", "batch_size": 4}, 4, 1, out_dir=tmp_path)
    assert not any(tmp_path.iterdir()), "nothing written"
    with pytest.raises(ValueError, match="seed"):
        wsm.run_campaign(s, "mtme", 10, -1, progress=False)
    with pytest.raises(ValueError, match="scenario"):
        wsm.evaluate_batch(3.5, good, [0])
    empty = wsm.evaluate_batch(s, np.empty((0, 10)), np.empty(0, dtype=np.int64))
    assert len(empty) == 0 and empty.f_suit.shape == (0,)


def test_campaign_load_errors(tmp_path):
    with pytest.raises(FileNotFoundError, match="archive.json"):
        wsm.Campaign.load(tmp_path)
    (tmp_path / "archive.json").write_text("{}")
    with pytest.raises(ValueError, match="archive.json"):
        wsm.Campaign.load(tmp_path)


# ----------------------------------------------------------------------------- optimizers


def test_tell_with_custom_costs(small_scenario):
    """The archive keeps, per task, the strictly best told cost and its metadata."""
    opt = wsm.optimizers.Random(small_scenario, seed=5, budget=25, batch_size=10)
    twin = wsm.optimizers.Random(small_scenario, seed=5, budget=25, batch_size=10)
    told = []
    rng = np.random.default_rng(0)
    while True:
        genomes, tasks = opt.ask()
        g2, t2 = twin.ask()
        assert np.array_equal(genomes, g2) and np.array_equal(tasks, t2), "deterministic"
        if len(tasks) == 0:
            break
        again = opt.ask()
        assert np.array_equal(again[0], genomes), "ask() before tell() repeats the batch"
        assert genomes.shape == (len(tasks), 10) and genomes.dtype == np.float64
        assert tasks.dtype == np.int64 and np.all((tasks >= 0) & (tasks < 4))
        assert np.all((genomes >= 0) & (genomes <= 1))
        costs = rng.random(len(tasks))
        feasible = costs < 0.5
        meta = {"f_ergo": costs / 2, "termination": [None if f else "fall" for f in feasible]}
        report = opt.tell(costs, feasible, meta)
        twin.tell(costs, feasible, meta)
        assert report.evaluations == len(tasks) and report.t_size is None
        told.extend(zip(tasks.tolist(), costs.tolist(), feasible.tolist(), genomes))
    assert len(told) == 25, "the last batch is truncated to the budget"
    assert opt.finished and opt.evaluations == 25 and opt.pending == 0
    assert opt.log["batch_evaluations"].tolist() == [10, 10, 5]
    with pytest.raises(ValueError, match="ask"):
        opt.tell([1.0], [True])
    a = opt.archive
    for task in range(4):
        mine = [(c, f, g) for t, c, f, g in told if t == task]
        c, f, g = min(mine, key=lambda x: x[0])
        assert a.f_suit[task] == c and np.array_equal(a.genomes[task], g)
        assert a.status[task] == ("suitable" if f else "terminated")
        assert a.f_ergo[task] == c / 2
        assert a.termination[task] == (None if f else "fall")
        assert np.allclose(small_scenario.to_physical(g), a.parameters[task])
    assert a.fail_rate() == np.mean(a.status != "suitable") == opt.log["fail_rate"][-1]


def test_seeds_are_asked_first(scenario_b):
    """As in a campaign, the scenario's seed behaviours come first, on every morphology,
    then the optimiser's batches (custom costs: no simulation). Without the statics, whose
    stances at rest would add seeds of their own."""
    d = scenario_b.to_dict()
    d["campaign"]["statics"] = False
    s = wsm.Scenario.from_dict(d).with_population([1.6, 1.85], [20.0, 28.0])
    opt = wsm.optimizers.Random(s, seed=2, budget=6, batch_size=2)
    genomes, tasks = opt.ask()
    assert tasks.tolist() == [0, 1, 2, 3]
    assert np.array_equal(genomes, np.tile(s.genome_of(KNOWN_GOOD), (4, 1)))
    assert opt.tell(np.ones(4), np.ones(4, bool)).improvements == 4
    genomes, tasks = opt.ask()
    assert len(tasks) == 2
    opt.tell(np.zeros(2), np.ones(2, bool))
    assert opt.finished and opt.log["batch_evaluations"].tolist() == [4, 2]


def test_namespace_exports_what_all_lists():
    assert {n for n in dir(wsm) if not n.startswith("_")} == set(wsm.__all__) - {"__version__"}
    assert wsm.ALGORITHMS == sorted(wsm.optimizers.CLASSES, key=wsm.ALGORITHMS.index)


def test_tell_checks_its_input(small_scenario):
    opt = wsm.optimizers.MTME(small_scenario, seed=1, budget=10, init_batch_size=4)
    genomes, tasks = opt.ask()
    assert len(tasks) == 4 and opt.pending == 4
    with pytest.raises(ValueError, match="feasible"):
        opt.tell(np.zeros(4))
    with pytest.raises(ValueError, match="got 5"):
        opt.tell(np.zeros(5), np.ones(5, bool))
    with pytest.raises(ValueError, match=r"feasible must have shape \(4,\)"):
        opt.tell(np.zeros(4), np.ones(3, bool))
    with pytest.raises(ValueError, match="unknown metadata"):
        opt.tell(np.zeros(4), np.ones(4, bool), {"cost": np.zeros(4)})
    other = wsm.BatchResult.concatenate([_fake_batch(genomes[::-1], tasks[::-1])])
    with pytest.raises(ValueError, match="not those of the pending batch"):
        opt.tell(other)
    # A prefix may be told; the rest of the batch is dropped.
    r = opt.tell(_fake_batch(genomes[:2], tasks[:2]))
    assert r.evaluations == 2 and opt.evaluations == 2 and opt.pending == 0
    # Pickling keeps the whole state: the next batch is the same.
    clone = pickle.loads(pickle.dumps(opt))
    assert isinstance(clone, wsm.optimizers.MTME)
    g1, t1 = opt.ask()
    g2, t2 = clone.ask()
    assert np.array_equal(g1, g2) and np.array_equal(t1, t2)
    restored = wsm.optimizers.Optimizer.from_checkpoint(opt.scenario, opt.checkpoint())
    assert np.array_equal(restored.ask()[0], g1)


def _fake_batch(genomes, tasks):
    n = len(tasks)
    inf = np.full(n, np.inf)
    objs = np.empty(n, dtype=object)
    return wsm.BatchResult(
        genomes=np.array(genomes), tasks=np.array(tasks), f_suit=np.arange(n, dtype=float),
        feasible=np.ones(n, bool), status=np.array(["suitable"] * n), f_perf=inf,
        f_ergo=np.zeros(n), eps_p=inf, eps_r=inf, simulated=np.zeros(n), termination=objs,
        error=objs.copy(),
    )


def test_ask_evaluate_tell_reproduces_run_campaign(small_scenario, reference):
    opt = wsm.optimizers.MTME(small_scenario, seed=SEED, budget=BUDGET, batch_size=4,
                              init_batch_size=4)
    sizes = []
    while True:
        genomes, tasks = opt.ask()
        if len(tasks) == 0:
            break
        sizes.append(len(tasks))
        report = opt.tell(wsm.evaluate_batch(small_scenario, genomes, tasks))
        assert report.evaluations == len(tasks)
    assert sizes == [4, 4, 4]
    mine = opt.campaign()
    assert mine.finished and reference.finished
    assert_same_campaign(mine, reference)
    # The variation batches ran (tournament sizes chosen by the bandit).
    assert np.isnan(reference.log["t_size"][0]) and np.all(reference.log["t_size"][1:] >= 1)
    assert mine.archive.exact_genomes


@pytest.mark.parametrize("cls", [wsm.optimizers.Random, wsm.optimizers.CmaSingle,
                                 wsm.optimizers.CmaAll])
def test_every_algorithm_reproduces_run_campaign(small_scenario, cls):
    budget = 4
    opt = cls(small_scenario, seed=11, budget=budget)
    mine = opt.run(threads=2)
    # (thread counts differ on purpose: they must not change the result)
    threads = 1 if cls is wsm.optimizers.Random else None
    ref = wsm.run_campaign(small_scenario, opt.name, budget, 11, threads=threads,
                           progress=False)
    assert ref.algorithm == mine.algorithm == opt.name
    assert mine.evaluations == budget
    assert_same_campaign(mine, ref)


# ------------------------------------------------------------------------------ campaigns


def test_the_archive_reba_is_that_of_re_evaluating_its_elites(reference):
    """Evaluations are deterministic: re-evaluating each elite gives the archive's REBA,
    bit for bit (and its cost)."""
    a = reference.archive
    r = wsm.evaluate_batch(reference.scenario, a.genomes, np.arange(len(a)))
    assert np.array_equal(r.f_suit, a.f_suit)
    for f in REBA_FIELDS:
        assert np.array_equal(getattr(r, f), getattr(a, f), equal_nan=True), f
    one = wsm.evaluate(reference.scenario, a.height[0], a.bmi[0], a.genomes[0], series=False)
    assert (one.reba_peak, one.reba_mean) == (a.reba_peak[0], a.reba_mean[0])


def test_run_campaign_arrays(reference):
    a = reference.archive
    n = 4
    for f in ("height", "bmi", "f_suit", "f_perf", "f_ergo", "eps_p", "eps_r"):
        assert getattr(a, f).shape == (n,) and getattr(a, f).dtype == np.float64, f
    assert a.parameters.shape == (n, 10) and a.parameters.dtype == np.float64
    assert a.belt_contact_time.shape == a.belt_peak_force.shape == (n,)
    for f in REBA_FIELDS:
        assert getattr(a, f).shape == (n,) and getattr(a, f).dtype == np.float64, f
    # Measured unless the elite ended before its first control step (terminated).
    measured = np.isfinite(a.reba_peak)
    assert measured.any() and np.all(measured | (a.status == "terminated")), a.reba_peak
    for f in REBA_FIELDS:
        assert np.array_equal(np.isfinite(getattr(a, f)), measured), f
    peak, mean = a.reba_peak[measured], a.reba_mean[measured]
    assert np.all((peak >= 1) & (peak <= 15) & (peak == np.round(peak))), peak
    assert np.all((mean >= 1) & (mean <= peak))
    c_peak, c_mean = a.reba_continuous_peak[measured], a.reba_continuous_mean[measured]
    assert np.all((c_mean >= 1) & (c_mean <= c_peak) & (c_peak <= 15) & (c_peak >= peak))
    assert a.grid("reba_peak").shape == (2, 2)
    assert a.genomes.shape == (n, 10)
    assert a.found_at.dtype == np.int64 and np.all((a.found_at >= 1) & (a.found_at <= BUDGET))
    # A suitable cell settled at its first suitable evaluation, at or before its elite's;
    # the others (no statics in this campaign: none proven) have not settled.
    ok = a.suitable
    assert np.all((a.settled_at[ok] >= 1) & (a.settled_at[ok] <= a.found_at[ok])), a.settled_at
    assert np.all(np.isnan(a.settled_at[~ok])), a.settled_at
    assert a.status.dtype.kind == "U" and a.termination.dtype == object
    assert set(a.status) <= {"suitable", "inaccurate", "terminated"}
    assert a.height.tolist() == [1.6, 1.6, 1.85, 1.85] and a.bmi.tolist() == [20, 28, 20, 28]
    lo, hi = reference.parameter_bounds.T
    assert np.all((a.parameters >= lo) & (a.parameters <= hi))
    s = reference.scenario
    for k in range(n):
        assert np.array_equal(s.to_physical(a.genomes[k]), a.parameters[k])
        term = a.termination[k]
        assert (term is None) == (a.status[k] != "terminated")
        if a.status[k] == "terminated":
            assert a.f_suit[k] == 2000.0
        elif a.status[k] == "inaccurate":
            assert a.f_suit[k] == pytest.approx(1000.0 + a.f_perf[k])
        else:
            assert a.f_suit[k] == a.f_ergo[k] and a.eps_p[k] <= 0.05
    log = reference.log
    assert log["evaluations"].tolist() == [4, 8, 12]
    assert log["batch_evaluations"].dtype == np.int64
    assert reference.fail_rate() == log["fail_rate"][-1] == reference.curve["fail_rate"][-1]
    assert reference.evaluations == BUDGET and reference.budget == BUDGET
    assert reference.wall_time > 0 and reference.algorithm == "mtme"
    assert s.campaign_defaults["evaluations"] == BUDGET
    assert s.campaign_defaults["seed"] == SEED
    df = a.to_pandas()
    assert len(df) == n and list(df.columns[:3]) == ["height", "bmi", "status"]
    assert np.array_equal(df["reba_peak"].to_numpy(), a.reba_peak, equal_nan=True)
    assert df["hand_gain"].tolist() == a.parameters[:, 3].tolist()


def test_run_campaign_matches_the_cli(cli_and_python_runs, small_scenario):
    cli_dir, py_dir, c = cli_and_python_runs
    for name in ("archive.json", "archive.csv", "log.csv", "resolved_scenario.toml"):
        assert (cli_dir / name).read_bytes() == (py_dir / name).read_bytes(), name
    for name in ("checkpoint.json", "suitability_map.png", "fail_rate.png",
                 "parameter_maps.png"):
        assert (py_dir / name).is_file(), name
    cli = wsm.Campaign.load(cli_dir)
    assert cli.scenario is not None and cli.evaluations == BUDGET
    a, b = c.archive, cli.archive
    for f in ARCHIVE_FIELDS[:-1]:
        assert same_values(getattr(a, f), getattr(b, f)), f
    assert list(a.status) == list(b.status) and list(a.termination) == list(b.termination)
    assert np.allclose(a.genomes, b.genomes, rtol=0, atol=1e-12)
    for k in c.log:
        assert same_values(c.log[k], cli.log[k]), k
    data = json.loads((cli_dir / "archive.json").read_text())
    assert data["algorithm"] == "mtme" and len(data["morphologies"]) == 4
    # Saving the in-memory campaign writes the same archive as the CLI.
    saved = c.save(py_dir / "saved")
    assert (py_dir / "saved" / "archive.json").read_bytes() == \
        (cli_dir / "archive.json").read_bytes()
    assert {p.name for p in saved} >= {"archive.json", "log.csv", "suitability_map.png",
                                       "resolved_scenario.toml"}
    again = wsm.Campaign.load(py_dir / "saved" / "archive.json")
    assert same_values(again.archive.f_suit, a.f_suit)
    # The run directory holds a checkpoint the optimisers can continue from.
    ckpt = (py_dir / "checkpoint.json").read_text()
    opt = wsm.optimizers.Optimizer.from_checkpoint(py_dir / "resolved_scenario.toml", ckpt)
    assert opt.evaluations == BUDGET and opt.finished and len(opt.ask()[1]) == 0
    resumed = opt.campaign().archive
    assert list(resumed.status) == list(a.status)
    assert np.array_equal(resumed.found_at, a.found_at)
    # (JSON text: equal to the last bit unless serde_json's float parsing rounds.)
    assert np.allclose(resumed.genomes, a.genomes, rtol=1e-15, atol=0)
    assert np.allclose(resumed.f_suit, a.f_suit, rtol=1e-15, atol=0)

def test_ctrl_c_stops_a_run_directory_campaign_after_its_batch(scenario_b, tmp_path):
    """SIGINT during ``run_campaign(out_dir=...)``: the batch in progress (the 4 seed
    evaluations of a 2 × 2 grid) finishes, the checkpoint is written with them, and
    KeyboardInterrupt says how to resume."""
    d = scenario_b.to_dict()
    d["population"]["heights"] = {"min": 1.60, "max": 1.85, "count": 2}
    d["population"]["bmis"] = {"min": 20.0, "max": 28.0, "count": 2}
    d["campaign"]["record"] = []
    d["campaign"]["statics"] = False  # the first batch is the 4 seeds, no stance seeds
    scen = tmp_path / "small_seeded.toml"
    scen.write_text(wsm.Scenario.from_dict(d).to_toml())
    out = tmp_path / "run"
    script = (
        "import sys, wsm\n"
        "wsm.run_campaign(wsm.Scenario.from_toml(sys.argv[1]), 'mtme', 6, 5,\n"
        "                 out_dir=sys.argv[2], threads=2, progress=False)\n"
    )
    # As from a shell: Ctrl-C not ignored. A child inherits an ignored SIGINT from its
    # parent, and Python then installs no KeyboardInterrupt handler (in the whole suite
    # the child finished its 6 evaluations and exited 0; alone, the test passed).
    p = subprocess.Popen([sys.executable, "-c", script, str(scen), str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    start = time.monotonic()
    while not (out / "resolved_scenario.toml").is_file():
        assert p.poll() is None, p.communicate()
        assert time.monotonic() - start < 60, "no run directory"
        time.sleep(0.005)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=600)
    assert p.returncode != 0
    assert "KeyboardInterrupt" in err and "interrupted after 4 of 6 evaluations" in err, err
    assert json.loads((out / "checkpoint.json").read_text())["evaluations"] == 4
    assert len((out / "evaluations.csv").read_text().splitlines()) == 5
    # The recordings and final outputs wait for the resume; the per-batch ones are there.
    assert (out / "archive.csv").is_file() and (out / "report.html").is_file()



# ---------------------------------------------------------------------------------- plots


def _cell_colour(fig, ax, x, y):
    """RGB of the rendered figure at data point (x, y)."""
    fig.canvas.draw()
    img = np.asarray(fig.canvas.buffer_rgba())[..., :3]
    px, py = ax.transData.transform((x, y))
    h = img.shape[0]
    return img[int(round(h - py)), int(round(px))].astype(int)


def test_plots(reference, known_good, tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # A 3 × 3 archive with every status, from a saved run directory.
    reference.save(tmp_path / "run")
    data = json.loads((tmp_path / "run" / "archive.json").read_text())
    m0 = data["morphologies"][0]
    statuses = ["suitable", "suitable", "inaccurate", "terminated", "suitable",
                "not_evaluated", "suitable", "inaccurate", "suitable"]
    data["heights"], data["bmis"] = [1.6, 1.7, 1.8], [20.0, 24.0, 28.0]
    data["morphologies"] = []
    for k, st in enumerate(statuses):
        m = dict(m0, height_m=data["heights"][k // 3], bmi=data["bmis"][k % 3], status=st,
                 f_ergo=0.1 + 0.02 * k, f_perf=0.5 * k, f_suit=0.1 + 0.02 * k,
                 termination="fall" if st == "terminated" else None)
        data["morphologies"].append(m)
    (tmp_path / "grid").mkdir()
    (tmp_path / "grid" / "archive.json").write_text(json.dumps(data))
    grid = wsm.Campaign.load(tmp_path / "grid")
    assert grid.archive.grid("status").shape == (3, 3) and grid.log["batch"].size == 0

    fig, ax = plt.subplots(figsize=(6, 5), dpi=80)
    assert wsm.plot.suitability_map(grid, ax=ax) is ax
    assert len(ax.collections) >= 3, "cells and contour lines"
    green = _cell_colour(fig, ax, 0, 0)        # suitable: green
    red = _cell_colour(fig, ax, 2, 0)          # inaccurate: red
    grey = _cell_colour(fig, ax, 2, 1)         # not evaluated: grey
    assert green[1] > green[0] and green[1] > green[2], green
    assert red[0] > red[1] + 30 and red[0] > red[2] + 30, red
    assert abs(grey[0] - grey[1]) < 10 and abs(grey[1] - grey[2]) < 10, grey
    assert "1/9" not in ax.get_title() and "4/9" in ax.get_title()
    fig.savefig(tmp_path / "map.png")
    plt.close(fig)

    ax = wsm.plot.suitability_map(reference)
    ax.figure.savefig(tmp_path / "map_ref.png")
    ax = wsm.plot.fail_rate({"mtme": [reference, reference], "again": reference})
    assert len(ax.get_lines()) == 2
    fig = wsm.plot.parameter_maps(reference)
    assert sum(a.get_visible() for a in fig.axes if a.get_title()) == 10
    fig.savefig(tmp_path / "params.png")
    fig = wsm.plot.time_series(known_good)
    fig.savefig(tmp_path / "series.png")
    for name in ("map.png", "map_ref.png", "params.png", "series.png"):
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    plt.close("all")


# -------------------------------------------------------------------------------- example


def test_small_campaign_example(tmp_path):
    """The example as a user runs it, on a budget of 4 evaluations (its seed batch on
    scenario B's 2 x 2 grid: the optimiser's batches are tested on the short scenario)."""
    script = ROOT / "examples" / "small_campaign.py"
    env = dict(os.environ, MPLBACKEND="Agg")
    out = subprocess.run([sys.executable, str(script), str(tmp_path), "--evaluations", "4"],
                         cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    png = tmp_path / "suitability_map.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 5_000
    assert (tmp_path / "run" / "archive.json").is_file()
    assert "4 evaluations" in out.stdout
    c = wsm.Campaign.load(tmp_path / "run")
    assert c.evaluations == 4 and len(c.archive) == 4
