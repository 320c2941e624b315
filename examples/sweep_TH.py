"""T_H against Gamma from a sweep, each seed a curve, with the fitted Gamma_c marked.

    shaker sweep default --quick --seeds 1,2 --out my-sweep
    PYTHONPATH=build/release/python /usr/bin/python3 examples/sweep_TH.py my-sweep
"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import shaker

directory = sys.argv[1] if len(sys.argv) > 1 else "sweep"
sweep = shaker.reader.read_sweep(directory)
fig, ax = plt.subplots(figsize=(6, 4))
for seed, table in sweep["sweeps"].items():
    ax.errorbar(table["Gamma"], table["T_H"], yerr=table["T_H_err"], marker="o", ms=3, label=f"seed {seed}")
    fit = sweep["fits"].get(seed, {})
    if fit.get("fit_ok"):
        ax.axvline(fit["gamma_c"], ls=":", color="grey")
ax.set_xlabel("Γ")
ax.set_ylabel("T_H [m²/s²]")
ax.set_yscale("log")
ax.legend()
fig.tight_layout()
fig.savefig(directory + "/T_H.png", dpi=150)
print("wrote", directory + "/T_H.png")
