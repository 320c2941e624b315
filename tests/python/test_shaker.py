"""The Python module against the CLI: the same library, so the same numbers, bit for bit."""
import json
import os
import subprocess
import tempfile

import numpy as np
import pytest

import shaker

SHAKER = os.environ["SHAKER_BINARY"]
SMALL = {"N": 200, "equilibrate_cycles": 5, "average_cycles": 10}
SMALL_SET = [a for k, v in SMALL.items() for a in ("--set", f"{k}={v}")]


def cli(*args):
    return subprocess.run([SHAKER, *args], check=True, capture_output=True, text=True).stdout


def without_times(summary):
    return {k: v for k, v in summary.items() if k not in ("wall_seconds", "speed")}


@pytest.mark.parametrize("backend", ["soft", "ed"])
def test_run_gives_the_cli_summary_bit_for_bit(backend):
    scene = shaker.Scene("default", SMALL)
    from_python = shaker.run(scene, backend=backend)
    from_cli = json.loads(cli("run", "default", "--backend", backend, *SMALL_SET, "--json", "--quiet"))
    assert without_times(from_python) == without_times(from_cli)
    assert from_python["T_H"] > 0
    # Counts are integers in --json and run() as in summary.json (they were floats: 3060.0), once, under
    # "counters"; the law and the diagnostics are numbers of their own blocks.
    count = "steps" if backend == "soft" else "events"
    assert isinstance(from_cli["counters"][count], int) and isinstance(from_python["counters"][count], int)
    assert count not in from_cli and count not in from_python
    assert all(isinstance(v, int) for v in from_cli["counters"].values())
    law = "dt" if backend == "soft" else "restitution_pair"
    assert isinstance(from_cli["law"][law], float) and law not in from_cli["counters"]


@pytest.mark.parametrize("backend", ["soft", "ed"])
def test_run_json_has_the_layout_of_summary_json(backend, tmp_path):
    scene = shaker.Scene("default", SMALL)
    printed = shaker.run(scene, backend=backend, out=str(tmp_path / "run"))
    written = json.loads((tmp_path / "run" / "summary.json").read_text())
    for block in ("counters", "diagnostics", "law"):
        assert printed[block] == written[block] and len(written[block]) > 0
    assert without_times(printed)["T_H"] == written["T_H"]


def states_equal(a, b):
    for key in ("x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz"):
        np.testing.assert_array_equal(a[key], b[key])


@pytest.mark.parametrize("backend", ["soft", "ed"])
def test_a_continued_simulation_is_deterministic_and_the_uninterrupted_one(backend):
    scene = shaker.Scene("default", SMALL)
    once = shaker.Simulation(scene, backend)
    once.advance(5)
    runs = []
    for _ in range(2):
        sim = shaker.Simulation(scene, backend)
        sim.advance(2)
        sim.advance(3)
        runs.append(sim)
    a, b = once.state(), runs[0].state()
    assert a["time"] == b["time"] == pytest.approx(5 / scene.nu)
    states_equal(b, runs[1].state())  # the same stops, the same bits
    # advance() stops at every whole cycle from the start, so 2 + 3 stops where 5 does: the same bits.
    states_equal(a, b)
    if backend == "soft":
        # Between whole cycles the soft clock is set to each stop's time rather than summed over the steps:
        # the plate's phase differs in its last bits and the layer's chaos grows that.
        short, split = shaker.Simulation(scene, backend), shaker.Simulation(scene, backend)
        short.advance(0.5)
        split.advance(0.2)
        split.advance(0.3)
        np.testing.assert_allclose(short.state()["x"], split.state()["x"], rtol=0, atol=1e-12)
    assert 0 <= a["plate_phase"] < 1
    assert once.counters()["collisions" if backend == "ed" else "particle_steps"] > 0


def test_initial_state_is_what_init_writes():
    scene = shaker.Scene("default", {"N": 300, "seed": 3})
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "init.xyz")
        cli("init", "default", "--set", "N=300", "--set", "seed=3", "-o", path)
        written = shaker.read_state(path, scene)
        read_back = shaker.reader.read_xyz(path)
    made = shaker.initial_state(scene)
    assert made["x"].shape == (300,)
    for key in ("x", "y", "z", "vx", "vy", "vz"):
        np.testing.assert_array_equal(made[key], written[key])
        np.testing.assert_array_equal(made[key], read_back[key])
    assert read_back["box"] == pytest.approx(scene.box)


def test_laws_are_the_cli_laws():
    scene = shaker.Scene("default")
    assert shaker.laws(scene) == json.loads(cli("laws", "default", "--json"))


def test_scenes_from_dicts_lists_and_files():
    a = shaker.Scene("default", {"Gamma": 1.5, "N": 100})
    b = shaker.Scene("default", ["Gamma=1.5", "N=100"])
    assert a.keys == b.keys and a.Gamma == 1.5 and a.N == 100
    paper = shaker.Scene(os.path.join(os.path.dirname(SHAKER), "..", "..", "scenes", "paper.ini"))
    assert paper.N == 2000
    with pytest.raises(ValueError, match="rho = 1.2"):
        shaker.Scene("default", {"rho": 1.2})
    with pytest.raises(ValueError, match="unknown key"):
        shaker.Scene("default", {"no_such_key": 1})


def test_reader_reads_a_run_and_a_sweep():
    with tempfile.TemporaryDirectory() as d:
        run_dir = os.path.join(d, "run")
        summary = shaker.run(shaker.Scene("default", SMALL), out=run_dir)
        run = shaker.reader.read_run(run_dir)
        assert run["summary"]["T_H"] == summary["T_H"]
        assert len(run["observables"]) == 15
        assert run["observables"]["T_H"].dtype == float
        assert run["final"]["x"].shape == (200,)
        # One MSD row an averaged cycle, from 0 at the window's first sample; and the cluster keys.
        assert run["msd"]["msd_m2"][0] == 0 and len(run["msd"]) == SMALL["average_cycles"]
        assert "immobile_fraction" in run["summary"] and "slow_fraction" in run["summary"]
        sweep_dir = os.path.join(d, "sweep")
        cli("sweep", "default", *SMALL_SET, "--gammas", "2,1", "--seeds", "1,2", "--jobs", "1",
            "--out", sweep_dir)
        sweep = shaker.reader.read_sweep(sweep_dir)
        assert sorted(sweep["sweeps"]) == [1, 2]
        np.testing.assert_array_equal(sweep["sweeps"][1]["Gamma"], [2, 1])
        assert sweep["fits"][2]["seed"] == 2
