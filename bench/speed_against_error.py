#!/usr/bin/python3
"""Speed against error, from the table of shaker_bench_speed_against_error.

  bench/speed_against_error.py CSV [--figure PNG] [--table MD]

For each Gamma it fits the converged soft references (t_c/200) as T(s) = a + b/s over the stiffness scales
(weighted least squares; a is the s -> infinity limit, its error from the covariance, scaled by sqrt(chi^2_red)
when that exceeds 1). Every run's T_H, T_V and kappa are then compared with that limit and with the reference
at its own s; the error bars combine both sides' block-averaging errors. The figure plots the relative error
of T_H and T_V against the CPU seconds per simulated cycle: colour is s, the marker is the backend and step.
"""
import argparse
import csv
import math
import sys

import numpy as np


def read(path):
    rows = []
    with open(path, encoding="utf-8") as f:
        for r in csv.DictReader(f):
            if r["cpu_s_per_cycle"] == "stopped":
                continue
            for k in ("Gamma", "stiffness_scale", "dt_fraction", "cpu_s_per_cycle", "T_H", "T_H_err", "T_V",
                      "T_V_err", "kappa", "kappa_err", "P0", "P0_err"):
                r[k] = float(r[k])
            rows.append(r)
    return rows


def limit(s, y, e):
    """a + b/s by weighted least squares: (a, error of a, chi^2_red)."""
    s, y, e = map(np.asarray, (s, y, e))
    A = np.column_stack([np.ones_like(s), 1 / s]) / e[:, None]
    coef, *_ = np.linalg.lstsq(A, y / e, rcond=None)
    cov = np.linalg.inv(A.T @ A)
    dof = len(s) - 2
    chi2 = float(np.sum(((A @ coef) - y / e) ** 2)) / dof if dof > 0 else 0.0
    scale = math.sqrt(chi2) if chi2 > 1 else 1.0
    return coef[0], math.sqrt(cov[0, 0]) * scale, chi2


def analyse(rows):
    out = {}
    for gamma in sorted({r["Gamma"] for r in rows}, reverse=True):
        refs = sorted((r for r in rows if r["Gamma"] == gamma and r["run"] == "soft t_c/200"),
                      key=lambda r: r["stiffness_scale"])
        if len(refs) < 2:
            continue
        lim = {q: limit([r["stiffness_scale"] for r in refs], [r[q] for r in refs], [r[q + "_err"] for r in refs])
               for q in ("T_H", "T_V", "kappa")}
        out[gamma] = (refs, lim)
    return out


def relative(value, err, ref, ref_err):
    return (value - ref) / ref, math.hypot(err, ref_err) / abs(ref)


def table(rows, limits):
    lines = ["| Γ | s | run | CPU s/cycle | T_H error vs s→∞ | T_V error vs s→∞ | T_H error vs t_c/200 at s | "
             "T_V error vs t_c/200 at s | κ | T_H/T_V |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    pct = lambda v, e: f"{100 * v:+.1f} ± {100 * e:.1f}%"
    for gamma, (refs, lim) in limits.items():
        ref_at = {r["stiffness_scale"]: r for r in refs}
        for r in sorted((r for r in rows if r["Gamma"] == gamma), key=lambda r: (r["stiffness_scale"], r["run"])):
            ref = ref_at.get(r["stiffness_scale"])
            cells = []
            for q in ("T_H", "T_V"):
                a, ae, _ = lim[q]
                cells.append(pct(*relative(r[q], r[q + "_err"], a, ae)))
            for q in ("T_H", "T_V"):
                if ref is None or ref is r:
                    cells.append("reference" if ref is r else "")
                else:
                    cells.append(pct(*relative(r[q], r[q + "_err"], ref[q], ref[q + "_err"])))
            ratio = r["T_H"] / r["T_V"]
            ratio_err = ratio * math.hypot(r["T_H_err"] / r["T_H"], r["T_V_err"] / r["T_V"])
            lines.append(f"| {gamma:g} | {r['stiffness_scale']:g} | {r['run']} | {r['cpu_s_per_cycle']:.3g} | "
                         + " | ".join(cells) + f" | {r['kappa']:.3f} ± {r['kappa_err']:.3f} | "
                         f"{ratio:.3f} ± {ratio_err:.3f} |")
        for q in ("T_H", "T_V", "kappa"):
            a, ae, chi2 = lim[q]
            unit = 1e4 if q != "kappa" else 1
            lines.append(f"| {gamma:g} | s → ∞ | limit of {q}, a + b/s | | {unit * a:.4g} ± {unit * ae:.2g}"
                         + (" cm²/s²" if q != "kappa" else "") + f" (χ²_red {chi2:.1f}) | | | | | |")
    return "\n".join(lines) + "\n"


def figure(rows, limits, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    stiffness = sorted({r["stiffness_scale"] for r in rows})
    colours = dict(zip(stiffness, plt.cm.viridis(np.linspace(0, 0.85, len(stiffness)))))
    markers = {"ed matched": "*", "soft t_c/25": "v", "soft t_c/50": "o", "soft t_c/100": "s", "soft t_c/200": "D"}
    gammas = list(limits)
    fig, axes = plt.subplots(2, len(gammas), figsize=(5.5 * len(gammas), 8), squeeze=False)
    for col, gamma in enumerate(gammas):
        refs, lim = limits[gamma]
        for row, q in enumerate(("T_H", "T_V")):
            ax = axes[row][col]
            a, ae, _ = lim[q]
            ax.axhspan(-ae / abs(a) * 100, ae / abs(a) * 100, color="0.85", zorder=0)
            ax.axhline(0, color="0.5", lw=0.8)
            for r in rows:
                if r["Gamma"] != gamma:
                    continue
                v, e = relative(r[q], r[q + "_err"], a, ae)
                ax.errorbar(r["cpu_s_per_cycle"], 100 * v, yerr=100 * e, marker=markers.get(r["run"], "x"),
                            ms=11 if r["run"] == "ed matched" else 7, color=colours[r["stiffness_scale"]],
                            capsize=2, ls="none")
            ax.set_xscale("log")
            ax.set_xlabel("CPU seconds per simulated cycle (N = 2000, one core)")
            ax.set_ylabel(f"{q} error against the s → ∞ limit, %")
            ax.set_title(f"Γ = {gamma:g}: {q}")
    handles = [plt.Line2D([], [], color=colours[s], marker="o", ls="none", label=f"s = {s:g}") for s in stiffness]
    handles += [plt.Line2D([], [], color="0.3", marker=m, ls="none", ms=9 if k == "ed matched" else 6, label=k)
                for k, m in markers.items()]
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=9, frameon=False)
    fig.suptitle("Speed against error: the soft law at stiffness scale s and step t_c/k,\nhard spheres matched to it (grey: the limit's own error)")
    fig.tight_layout(rect=(0, 0.08, 1, 0.95))
    fig.savefig(path, dpi=110)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("csv")
    p.add_argument("--figure", default="")
    p.add_argument("--table", default="")
    a = p.parse_args()
    try:
        rows = read(a.csv)
    except (OSError, KeyError, ValueError) as e:
        print(f"speed_against_error.py: {a.csv}: {e}", file=sys.stderr)
        return 2
    limits = analyse(rows)
    text = table(rows, limits)
    if a.table:
        with open(a.table, "w", encoding="utf-8") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    if a.figure:
        figure(rows, limits, a.figure)
    return 0


if __name__ == "__main__":
    sys.exit(main())
