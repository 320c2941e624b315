"""A snapshot of the layer seen from above, the discs to scale, coloured by height above the plate.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/snapshot.py [Gamma]
"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import PatchCollection
from matplotlib.patches import Circle

import shaker

gamma = float(sys.argv[1]) if len(sys.argv) > 1 else 0.6
scene = shaker.Scene("default", {"Gamma": gamma})
sim = shaker.Simulation(scene, "ed")
sim.advance(100)
state = sim.state()
fig, ax = plt.subplots(figsize=(6, 6))
discs = PatchCollection([Circle((x, y), state["radius"]) for x, y in zip(state["x"], state["y"])],
                        cmap="viridis")
discs.set_array((state["z"] - state["radius"] - state["plate_height"]) / state["radius"])
ax.add_collection(discs)
ax.set_xlim(0, state["box"]), ax.set_ylim(0, state["box"]), ax.set_aspect("equal")
ax.set_xlabel("x [m]"), ax.set_ylabel("y [m]")
fig.colorbar(discs, ax=ax, label="height above the plate [R]")
ax.set_title(f"Γ = {gamma}, t = {state['time']:.2f} s")
fig.savefig(f"snapshot_Gamma_{gamma}.png", dpi=150)
print(f"wrote snapshot_Gamma_{gamma}.png")
