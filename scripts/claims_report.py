#!/usr/bin/python3
"""Tables for the paper's two claims from phase diagrams that shaker wrote (docs/CLAIMS.md).

    PYTHONPATH=build/release/python /usr/bin/python3 scripts/claims_report.py DIR[:KEY=VALUE] ... \
        [--at 0.6,0.5] [--target 0.763] [--csv FILE]

Each DIR is a `shaker phase-diagram --out` over one or two keys. For each it prints, as markdown:
  - Gamma_c at every grid point (the fit T_H = B (Gamma - Gamma_c), mean over seeds, its error);
  - cluster stability below Gamma_c, measured directly and not through Gamma_c: the immobile fraction
    (within 0.25 R over 20 cycles, core/cluster_observer) and the hexagonal fraction (|psi_6| > 0.7) at each
    Gamma of --at, from every grid point's sweep tables (mean over seeds);
  - where Gamma_c crosses --target along the first key, by linear interpolation between neighbouring grid
    points, for each value of the second key.
A one-key map run at a fixed value of another key (`--set beta=0.5`) is named DIR:beta=0.5; --csv then
writes all of them as one two-key table (first key, that key, Gamma_c, its error, and the fractions at each
--at), which scripts/figures/claims_maps.gp draws.
"""
import argparse
import glob
import os

import numpy as np

from shaker import reader


def grid(directory):
    pd = reader.read_phase_diagram(directory)
    keys = pd["json"]["keys"]
    rows = np.atleast_1d(pd["table"])
    return keys, rows


def point_directory(directory, keys, row):
    """The grid point's directory, named KEY_VALUE[_KEY_VALUE] (apps/phase_diagram.cpp)."""
    for candidate in sorted(glob.glob(os.path.join(directory, keys[0] + "_*"))):
        rest = os.path.basename(candidate)[len(keys[0]) + 1:]
        parts = rest.split("_" + keys[1] + "_") if len(keys) > 1 else [rest]
        try:
            values = [float(p) for p in parts]
        except ValueError:
            continue
        if len(values) == len(keys) and all(np.isclose(v, row[k]) for v, k in zip(values, keys)):
            return candidate
    raise SystemExit(f"claims_report: no directory for {dict((k, row[k]) for k in keys)} in {directory}")


def fractions(point_dir, gamma):
    """Mean immobile and hexagonal fractions at gamma over the point's seeds (nan where not swept)."""
    sweep = reader.read_sweep(point_dir)["sweeps"]
    immobile, hexagonal = [], []
    for table in sweep.values():
        table = np.atleast_1d(table)
        hit = np.isclose(table["Gamma"], gamma)
        if hit.any():
            immobile.append(float(table["immobile_fraction"][hit][0]))
            hexagonal.append(float(table["hexagonal_fraction"][hit][0]))
    if not immobile:
        return float("nan"), float("nan")
    return float(np.mean(immobile)), float(np.mean(hexagonal))


def markdown(header, body):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in body]
    return "\n".join(lines)


def report(directory, at, target, csv_rows, fixed=None):
    keys, rows = grid(directory)
    first, second = keys[0], (keys[1] if len(keys) > 1 else None)
    print(f"### {directory}\n")
    seconds = sorted(set(float(r[second]) for r in rows)) if second else [None]
    firsts = sorted(set(float(r[first]) for r in rows))

    def row_at(a, b):
        for r in rows:
            if np.isclose(r[first], a) and (second is None or np.isclose(r[second], b)):
                return r
        return None

    head = [f"{second} \\ {first}" if second else first] + [f"{a:g}" for a in firsts]
    body = []
    for b in seconds:
        cells = [f"{b:g}" if second else "Gamma_c"]
        for a in firsts:
            r = row_at(a, b)
            ok = r is not None and np.isfinite(r["Gamma_c"])
            cells.append(f"{r['Gamma_c']:.3f} ± {r['Gamma_c_err']:.3f}" if ok else "—")
        body.append(cells)
    print("Gamma_c:\n")
    print(markdown(head, body) + "\n")

    for gamma in at:
        body = []
        for b in seconds:
            cells = [f"{b:g}" if second else f"Gamma = {gamma:g}"]
            for a in firsts:
                r = row_at(a, b)
                imm, hexa = fractions(point_directory(directory, keys, r), gamma) if r is not None else (
                    float("nan"), float("nan"))
                cells.append("—" if np.isnan(imm) else f"{imm:.2f} / {hexa:.3f}")
            body.append(cells)
        print(f"Immobile / hexagonal fraction at Gamma = {gamma:g}:\n")
        print(markdown(head, body) + "\n")

    for b in seconds:
        for a in firsts:
            r = row_at(a, b)
            if r is None:
                continue
            point = point_directory(directory, keys, r)
            y = b if second else fixed[1]
            csv_rows.append([a, y, float(r["Gamma_c"]), float(r["Gamma_c_err"])] +
                            [v for gamma in at for v in fractions(point, gamma)])

    print(f"Where Gamma_c = {target} along {first}:\n")
    for b in seconds:
        pts = [(a, row_at(a, b)) for a in firsts]
        pts = [(a, float(r["Gamma_c"]), float(r["Gamma_c_err"])) for a, r in pts
               if r is not None and np.isfinite(r["Gamma_c"])]
        found = []
        for (a0, g0, e0), (a1, g1, e1) in zip(pts, pts[1:]):
            if (g0 - target) * (g1 - target) <= 0 and g0 != g1:
                s = (target - g0) / (g1 - g0)
                found.append(f"{first} ≈ {a0 + s * (a1 - a0):.3g} (between {a0:g}: {g0:.3f} ± {e0:.3f} and "
                             f"{a1:g}: {g1:.3f} ± {e1:.3f})")
        label = f"{second} = {b:g}: " if second else ""
        print(f"- {label}" + ("; ".join(found) if found else "not crossed on this grid"))
    print()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("directories", nargs="+")
    parser.add_argument("--at", default="0.6,0.5", help="Gammas below Gamma_c for the stability tables")
    parser.add_argument("--target", type=float, default=0.763, help="the Gamma_c to locate (the paper's)")
    parser.add_argument("--csv", help="write every grid point as one two-key table")
    args = parser.parse_args()
    at = [float(x) for x in args.at.split(",")]
    rows, names = [], None
    for item in args.directories:
        directory, _, fixed = item.partition(":")
        fixed = (fixed.split("=")[0], float(fixed.split("=")[1])) if fixed else None
        keys = grid(directory)[0]
        these = [keys[0], keys[1] if len(keys) > 1 else (fixed[0] if fixed else "none")]
        if names and names != these:
            raise SystemExit(f"claims_report: {item} maps {these}, the others {names}")
        names = these
        report(directory, at, args.target, rows, fixed if fixed else (None, float("nan")))
    if args.csv:
        with open(args.csv, "w") as out:
            columns = names + ["Gamma_c", "Gamma_c_err"]
            columns += [f"{kind}_at_{gamma:g}" for gamma in at for kind in ("immobile", "hexagonal")]
            out.write(",".join(columns) + "\n")
            for r in rows:
                out.write(",".join(f"{v:.6g}" for v in r) + "\n")


if __name__ == "__main__":
    main()
