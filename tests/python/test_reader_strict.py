"""shaker.reader is as strict as the C++ readers: damaged files raise ValueError naming file and line, never
return wrong data quietly; and a fuzz of random damage finds no other outcome."""
import os
import random
import re
import shutil
import subprocess

import numpy as np
import pytest

from shaker import reader

SHAKER = os.environ["SHAKER_BINARY"]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("reader") / "run")
    subprocess.run([SHAKER, "run", "default", "--quiet", "--set", "N=100", "--set", "equilibrate_cycles=2",
                    "--set", "average_cycles=3", "--out", out], check=True, capture_output=True)
    return out


def damaged(run_dir, tmp_path, name, change):
    path = str(tmp_path / name)
    text = open(os.path.join(run_dir, name)).read()
    open(path, "w").write(change(text))
    return path


def test_damaged_xyz_files_raise(run_dir, tmp_path):
    good = reader.read_xyz(os.path.join(run_dir, "final.xyz"))
    assert len(good["x"]) == 100
    cases = {
        "truncated": (lambda t: "\n".join(t.splitlines()[:-1]) + "\n", "100 spheres announced, 99 lines follow"),
        "reordered": (lambda t: t.replace("pos:R:3:radius:R:1", "radius:R:1:pos:R:3"), "Properties must be"),
        "short row": (lambda t: re.sub(r"\n(X \d+ \S+) \S+", r"\n\1", t, count=1), "11 fields, 12 expected"),
        "garbage": (lambda t: re.sub(r"\n(X \d+) \S+", r"\n\1 abc", t, count=1), "could not convert"),
        "bad count": (lambda t: "x" + t, "is not a sphere count"),
        "repeated id": (lambda t: re.sub(r"\nX 1 ", "\nX 0 ", t, count=1), "the ids are not 0 .. 99"),
    }
    for name, (change, message) in cases.items():
        path = damaged(run_dir, tmp_path, "final.xyz", change)
        with pytest.raises(ValueError, match=re.escape(message)):
            reader.read_xyz(path)
    for frame in (-1, 1, 0.5):
        with pytest.raises(ValueError, match="frame"):
            reader.read_xyz(os.path.join(run_dir, "final.xyz"), frame)


def test_damaged_tables_raise(run_dir, tmp_path):
    good = reader.table(os.path.join(run_dir, "observables.csv"))
    assert good.dtype["cycle"].kind == "i" and good.dtype["T_H"].kind == "f" and good.dtype["window"].kind == "U"
    cases = {
        "cut mid-row": (lambda t: t[:-5], "the last line is incomplete"),
        "short row": (lambda t: t.replace("\n", "\n1,2\n", 1), "line 2 has 2 cells, the header 9"),
        "garbage cell": (lambda t: re.sub(r"\n(\d+),[^,]+,", r"\n\1,abc,", t, count=1),
                         "line 2, column time_s: 'abc' is not a number"),
        "empty": (lambda t: "", "empty"),
    }
    for name, (change, message) in cases.items():
        path = damaged(run_dir, tmp_path, "observables.csv", change)
        with pytest.raises(ValueError, match=re.escape(message)):
            reader.table(path)


def test_missing_directories_raise(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such directory"):
        reader.read_sweep(str(tmp_path / "nothing"))
    with pytest.raises(FileNotFoundError, match="no seed_"):
        reader.read_sweep(str(tmp_path))
    with pytest.raises(FileNotFoundError):
        reader.read_run(str(tmp_path / "nothing"))


def mutate(text, rng):
    kind = rng.randrange(4)
    if kind == 0:  # truncate anywhere
        return text[:rng.randrange(len(text))]
    if kind == 1:  # one character replaced
        k = rng.randrange(len(text))
        return text[:k] + rng.choice("x,.-e 9\n\"") + text[k + 1:]
    lines = text.splitlines(keepends=True)
    k = rng.randrange(len(lines))
    return "".join(lines[:k] + lines[k + 1:]) if kind == 2 else "".join(lines[:k] + [lines[k]] + lines[k:])


def test_fuzzed_files_raise_or_read_whole(run_dir, tmp_path):
    rng = random.Random(20261222)
    xyz = open(os.path.join(run_dir, "final.xyz")).read()
    csv = open(os.path.join(run_dir, "observables.csv")).read()
    good = reader.table(os.path.join(run_dir, "observables.csv"))
    path_x, path_c = str(tmp_path / "f.xyz"), str(tmp_path / "f.csv")
    outcomes = {"raised": 0, "read": 0}
    for _ in range(300):
        open(path_x, "w").write(mutate(xyz, rng))
        try:
            s = reader.read_xyz(path_x)
        except ValueError:
            outcomes["raised"] += 1
        else:  # whatever it read is whole: every sphere of the count, each id once
            outcomes["read"] += 1
            n = len(s["x"])
            assert all(len(s[k]) == n for k in ("y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "id"))
            assert sorted(s["id"].tolist()) == list(range(n))
        open(path_c, "w").write(mutate(csv, rng))
        try:
            t = reader.table(path_c)
        except ValueError:
            outcomes["raised"] += 1
        else:  # the same columns; no numeric column turned into text
            outcomes["read"] += 1
            if t.dtype.names == good.dtype.names:
                for name in ("T_H", "T_V", "Gamma"):
                    assert t.dtype[name].kind in "fi"
    assert outcomes["raised"] > 100 and outcomes["read"] > 10  # both outcomes are exercised
