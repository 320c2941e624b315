"""Readers for what shaker writes: run directories, sweeps, phase diagrams and extended XYZ states.

Columns keep the names the files give them (docs/OUTPUTS.md), in SI units. Tables come back as numpy
structured arrays (``table["T_H"]``), summaries as dicts.
"""
import glob
import json
import os

import numpy as np


def table(path):
    """A CSV table shaker wrote, as a numpy structured array with its header's names."""
    return np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")


def read_run(directory):
    """A finished run directory: summary (dict), observables (per cycle), phase_resolved, histograms, msd,
    cluster_sizes, final."""
    out = {"summary": json.load(open(os.path.join(directory, "summary.json")))}
    for name in ("observables", "phase_resolved", "histograms", "msd", "cluster_sizes"):
        path = os.path.join(directory, name + ".csv")
        if os.path.exists(path):
            out[name] = table(path)
    out["final"] = read_xyz(os.path.join(directory, "final.xyz"))
    return out


def read_sweep(directory):
    """A sweep: its seeds' tables {seed: structured array} and fits {seed: dict} (directory = its --out)."""
    sweeps, fits = {}, {}
    for seed_dir in sorted(glob.glob(os.path.join(directory, "seed_*"))):
        seed = int(os.path.basename(seed_dir).split("_")[1])
        if os.path.exists(os.path.join(seed_dir, "sweep.csv")):
            sweeps[seed] = table(os.path.join(seed_dir, "sweep.csv"))
        if os.path.exists(os.path.join(seed_dir, "fit.json")):
            fits[seed] = json.load(open(os.path.join(seed_dir, "fit.json")))
    return {"sweeps": sweeps, "fits": fits}


def read_phase_diagram(directory):
    """A phase diagram: its table (one column per grid key, then Gamma_c ...) and its JSON."""
    return {"table": table(os.path.join(directory, "phase_diagram.csv")),
            "json": json.load(open(os.path.join(directory, "phase_diagram.json")))}


def read_xyz(path, frame=0):
    """One frame of an extended XYZ file shaker wrote (a state, a snapshot, or a trajectory's frame), as a
    dict of numpy arrays (x, y, z, vx, vy, vz, wx, wy, wz, id) with time, box, radius and the comment's keys."""
    with open(path) as f:
        lines = f.read().splitlines()
    start = 0
    for _ in range(frame):
        start += int(lines[start]) + 2
    n = int(lines[start])
    comment = lines[start + 1]
    rows = [line.split() for line in lines[start + 2:start + 2 + n]]
    with_id = "id:I:1" in comment
    numbers = np.array([r[2:] if with_id else r[1:] for r in rows], dtype=float)
    out = {name: numbers[:, k] for k, name in
           enumerate(["x", "y", "z", "radius_column", "vx", "vy", "vz", "wx", "wy", "wz"])}
    out["id"] = np.array([int(r[1]) for r in rows]) if with_id else np.arange(n)
    order = np.argsort(out["id"])
    for key in list(out):
        out[key] = out[key][order]
    out["radius"] = float(out.pop("radius_column")[0])
    fields = {}
    for part in comment.replace('"', " ").split():
        if "=" in part:
            k, v = part.split("=", 1)
            fields[k] = v
    out["time"] = float(fields.get("Time", "nan"))
    lattice = comment.split('Lattice="')[1].split('"')[0].split()
    out["box"] = float(lattice[0])
    out["comment"] = comment
    return out


def to_ase(state):
    """An ase.Atoms of a read_xyz() frame, when ASE is installed (positions in Angstrom, as ASE expects)."""
    from ase import Atoms  # optional dependency
    positions = np.column_stack([state["x"], state["y"], state["z"]]) * 1e10
    atoms = Atoms(symbols=["X"] * len(state["x"]), positions=positions,
                  cell=[state["box"] * 1e10, state["box"] * 1e10, 0], pbc=[True, True, False])
    return atoms
