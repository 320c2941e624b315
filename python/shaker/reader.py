"""Readers for what shaker writes: run directories, sweeps, phase diagrams and extended XYZ states.

Columns keep the names the files give them (docs/OUTPUTS.md), in SI units. Tables come back as numpy
structured arrays (``table["T_H"]``), summaries as dicts.
"""
import glob
import json
import os

import numpy as np


_MISSING = {"", "nan", "none", "null"}


def _number(cell):
    try:
        return float(cell)
    except ValueError:
        return None


def table(path):
    """A CSV table shaker wrote, as a numpy structured array (one row or more) with its header's names.

    As strict as the C++ readers: a file that does not end its last line (truncated), a row with another count
    of cells than the header, or a column of numbers with one cell that is not a number raises ValueError
    naming the file, line and column. Empty, nan, none and null cells of a numeric column read as NaN; a
    column of whole numbers reads as integers."""
    import csv

    with open(path, encoding="utf-8", newline="") as f:
        text = f.read()
    if not text:
        raise ValueError(f"{path}: empty (no header)")
    if not text.endswith("\n"):
        raise ValueError(f"{path}: the last line is incomplete (a truncated file?)")
    rows = list(csv.reader(text.splitlines()))
    names, body = rows[0], rows[1:]
    for k, row in enumerate(body, start=2):
        if len(row) != len(names):
            raise ValueError(f"{path}: line {k} has {len(row)} cells, the header {len(names)}")
    columns = []
    for c, name in enumerate(names):
        cells = [row[c] for row in body]
        numbers = [_number(x) for x in cells]
        present = [x for x in cells if x.strip().lower() not in _MISSING]
        numeric = [x for x in present if _number(x) is not None]
        if numeric and len(numeric) < len(present):
            k = next(i for i, x in enumerate(cells) if x.strip().lower() not in _MISSING and _number(x) is None)
            raise ValueError(f"{path}: line {k + 2}, column {name}: '{cells[k]}' is not a number "
                             "(the column's other cells are)")
        if numeric or not present:
            values = [np.nan if x.strip().lower() in _MISSING else v for x, v in zip(cells, numbers)]
            whole = all(x.strip().lstrip("+-").isdigit() for x in present) and len(present) == len(cells)
            columns.append(np.array(values, dtype=np.int64 if whole and present else float))
        else:
            columns.append(np.array(cells, dtype=str))
    dtype = [(name, col.dtype) for name, col in zip(names, columns)]
    out = np.empty(len(body), dtype=dtype)
    for name, col in zip(names, columns):
        out[name] = col
    return out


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
    seed_dirs = sorted(glob.glob(os.path.join(directory, "seed_*")))
    if not os.path.isdir(directory):
        raise FileNotFoundError(f"{directory}: no such directory")
    if not seed_dirs:
        raise FileNotFoundError(f"{directory}: no seed_* directories (not a sweep's --out?)")
    sweeps, fits = {}, {}
    for seed_dir in seed_dirs:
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


_PROPERTIES = {"species:S:1:id:I:1:pos:R:3:radius:R:1:velo:R:3:omega:R:3": True,
               "species:S:1:pos:R:3:radius:R:1:velo:R:3:omega:R:3": False}  # with the id column or not


def _frame_starts(path, lines):
    """The first line of every frame, each frame's count and its lines checked to be there."""
    end = len(lines)
    while end > 0 and not lines[end - 1].strip():  # blank lines after the last frame
        end -= 1
    starts, start = [], 0
    while start < end:
        try:
            n = int(lines[start])
        except ValueError:
            raise ValueError(f"{path}: line {start + 1}: '{lines[start]}' is not a sphere count") from None
        if n < 1 or start + 2 + n > len(lines):
            raise ValueError(f"{path}: line {start + 1}: {n} spheres announced, "
                             f"{max(0, len(lines) - start - 2)} lines follow (a truncated file?)")
        starts.append(start)
        start += n + 2
    return starts


def read_xyz(path, frame=0):
    """One frame of an extended XYZ file shaker wrote (a state, a snapshot, or a trajectory's frame), as a
    dict of numpy arrays (x, y, z, vx, vy, vz, wx, wy, wz, id) with time, box, radius and the comment's keys.
    A file that is not what shaker writes (another Properties layout, a short row, a missing frame, a cell
    that is not a number) raises ValueError naming the file and line."""
    if not isinstance(frame, (int, np.integer)) or frame < 0:
        raise ValueError(f"{path}: frame {frame!r}: allowed: a whole number >= 0")
    with open(path) as f:
        lines = f.read().splitlines()
    starts = _frame_starts(path, lines)
    if frame >= len(starts):
        raise ValueError(f"{path}: frame {frame} asked for, the file holds {len(starts)}")
    return _parse_frame(path, lines, starts[frame], frame)


def read_xyz_frames(path):
    """Every frame of an extended XYZ file (a trajectory), read once, as read_xyz gives each."""
    with open(path) as f:
        lines = f.read().splitlines()
    return [_parse_frame(path, lines, start, k) for k, start in enumerate(_frame_starts(path, lines))]


def _parse_frame(path, lines, start, frame):
    n = int(lines[start])
    comment = lines[start + 1]
    fields = {}
    for part in comment.replace('"', " ").split():
        if "=" in part:
            key, v = part.split("=", 1)
            fields[key] = v
    with_id = _PROPERTIES.get(fields.get("Properties"))
    if with_id is None:
        raise ValueError(f"{path}: line {start + 2}: Properties must be one of {', '.join(_PROPERTIES)}")
    width = 12 if with_id else 11
    rows = []
    for k in range(start + 2, start + 2 + n):
        r = lines[k].split()
        if len(r) != width:
            raise ValueError(f"{path}: line {k + 1}: {len(r)} fields, {width} expected")
        rows.append(r)
    try:
        numbers = np.array([r[2:] if with_id else r[1:] for r in rows], dtype=float)
        ids = np.array([int(r[1]) for r in rows]) if with_id else np.arange(n)
    except ValueError as e:
        raise ValueError(f"{path}: frame {frame}: {e}") from None
    out = {name: numbers[:, k] for k, name in
           enumerate(["x", "y", "z", "radius_column", "vx", "vy", "vz", "wx", "wy", "wz"])}
    out["id"] = ids
    if sorted(ids.tolist()) != list(range(n)):
        raise ValueError(f"{path}: frame {frame}: the ids are not 0 .. {n - 1}, each once")
    order = np.argsort(out["id"])
    for key in list(out):
        out[key] = out[key][order]
    out["radius"] = float(out.pop("radius_column")[0])
    try:
        out["time"] = float(fields.get("Time", "nan"))
        lattice = comment.split('Lattice="')[1].split('"')[0].split()
        out["box"] = float(lattice[0])
    except (IndexError, ValueError):
        raise ValueError(f"{path}: line {start + 2}: no Lattice=\"...\" box or Time") from None
    out["comment"] = comment
    return out


def to_ase(state):
    """An ase.Atoms of a read_xyz() frame, when ASE is installed (positions in Angstrom, as ASE expects)."""
    from ase import Atoms  # optional dependency
    positions = np.column_stack([state["x"], state["y"], state["z"]]) * 1e10
    atoms = Atoms(symbols=["X"] * len(state["x"]), positions=positions,
                  cell=[state["box"] * 1e10, state["box"] * 1e10, 0], pbc=[True, True, False])
    return atoms
