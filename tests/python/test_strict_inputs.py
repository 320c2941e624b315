"""The module is as strict as the CLI: initial states, output directories, overrides, run lengths, Ctrl-C."""
import os
import re
import signal
import subprocess
import threading

import numpy as np
import pytest

import shaker

SHAKER = os.environ["SHAKER_BINARY"]
SMALL = {"N": 100, "equilibrate_cycles": 1, "average_cycles": 2}


def scene(**more):
    return shaker.Scene("default", {**SMALL, **more})


def test_a_state_dict_gets_the_state_files_checks():
    s = scene()
    good = shaker.initial_state(s)
    shaker.Simulation(s, "soft", good)  # accepted
    cases = {
        "box": (lambda d: d.update(box=0.5), "box side 0.5 m differs"),
        "count": (lambda d: d.update({k: np.concatenate([d[k], d[k]]) for k in
                                       ("x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz")}),
                  "holds 200 spheres but the scene has N = 100"),
        "time": (lambda d: d.update(time=1e300), "allowed range [0, 1e7] s"),
        "nan": (lambda d: d["vx"].__setitem__(3, np.nan), "sphere 3 has a non-finite"),
        "fast": (lambda d: d["vz"].__setitem__(4, 1e300), "sphere 4 moves at 1e+300 m/s"),
        "high": (lambda d: d["z"].__setitem__(5, 1e300), "sphere 5 is at z = 1e+300 m"),
        "below": (lambda d: d["z"].__setitem__(6, -1.0), "sphere 6 lies below the plate"),
        "missing": (lambda d: d.pop("y"), "the state dict has no 'y'"),
    }
    for name, (spoil, message) in cases.items():
        d = {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in good.items()}
        spoil(d)
        for call in (lambda: shaker.Simulation(s, "soft", d), lambda: shaker.run(s, initial=d)):
            with pytest.raises(shaker.InputError, match=re.escape(message)):
                call()
    with pytest.raises(shaker.InputError, match="a state dict .* or a state file's path"):
        shaker.Simulation(s, "soft", 3)


def test_initial_may_be_a_state_file(tmp_path):
    s = scene()
    path = str(tmp_path / "start.xyz")
    subprocess.run([SHAKER, "init", "default", "--set", "N=100", "-o", path], check=True, capture_output=True)
    a = shaker.Simulation(s, "soft", path).state()
    b = shaker.Simulation(s, "soft", shaker.read_state(path, s)).state()
    assert np.array_equal(a["x"], b["x"])
    with pytest.raises(shaker.InputError, match="holds 100 spheres but the scene has N = 50"):
        shaker.Simulation(shaker.Scene("default", {**SMALL, "N": 50}), "soft", path)


def test_run_out_refuses_a_finished_run_and_other_directories(tmp_path):
    s = scene()
    out = str(tmp_path / "r")
    shaker.run(s, out=out)
    before = open(os.path.join(out, "summary.json")).read()
    with pytest.raises(shaker.InputError, match="holds a complete run already"):
        shaker.run(s, out=out)
    assert open(os.path.join(out, "summary.json")).read() == before
    sweep = str(tmp_path / "sw")
    os.makedirs(os.path.join(sweep, "seed_1"))
    with pytest.raises(shaker.InputError, match="holds a sweep"):
        shaker.run(s, out=sweep)


def test_overrides_as_one_string_and_bad_types():
    assert shaker.Scene("default", "Gamma=1").Gamma == 1
    with pytest.raises(shaker.InputError, match="a dict .* or a list"):
        shaker.Scene("default", 3)


def test_advance_refuses_runs_beyond_the_cli_limit():
    sim = shaker.Simulation(scene(), "soft")
    for bad in (1e12, -1, float("nan"), float("inf")):
        with pytest.raises(shaker.InputError, match="allowed: >= 0 and at most 1e9"):
            sim.advance(bad)


def test_ctrl_c_stops_advance_at_a_cycle_end():
    sim = shaker.Simulation(shaker.Scene("default", {"N": 400}), "soft")
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sim.advance(1e6)  # hours, unless Ctrl-C stops it
    timer.cancel()
    cycles = sim.time * 70
    assert 0 < cycles < 1e5 and abs(cycles - round(cycles)) < 1e-6  # stopped on a whole cycle


def test_ctrl_c_stops_run_after_its_checkpoint(tmp_path):
    out = str(tmp_path / "long")
    s = shaker.Scene("default", {"N": 400, "equilibrate_cycles": 0, "average_cycles": 1e6})
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        shaker.run(s, out=out)
    timer.cancel()
    assert os.path.exists(os.path.join(out, "checkpoint.bin"))
    assert not os.path.exists(os.path.join(out, "summary.json"))
    # Python's own handler is back.
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_fuzzed_scene_overrides_give_input_errors_only():
    """Random keys and values through Scene and run, as the C++ fuzz drives --set: a scene or InputError."""
    import random

    rng = random.Random(20261222)
    keys = [k for k, _ in shaker.keys()] if isinstance(shaker.keys(), list) else list(shaker.keys())
    values = ["0", "-1", "1e300", "nan", "inf", "0x1", "+0.5", "1e-320", "abc", "", " 2", "true", "none",
              "ramp", "1:2", "6:200, 2:200", "\u00e9", "1,2", "0.3", "100"]
    built = refused = 0
    for _ in range(400):
        overrides = {rng.choice(keys): rng.choice(values) for _ in range(rng.randrange(1, 3))}
        overrides.update({"N": "30", "equilibrate_cycles": "0", "average_cycles": "1"})
        try:
            s = shaker.Scene("default", overrides)
        except shaker.InputError as e:
            assert str(e) and "\n" not in str(e)  # one line
            refused += 1
            continue
        built += 1
        assert s.N == 30
    assert built > 20 and refused > 100
