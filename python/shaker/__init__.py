"""shaker: vibrated granular monolayers (Nie, Ben-Naim & Chen), soft-sphere MD and event-driven hard spheres.

Everything is in SI units. The simulation runs in the C++ library the `shaker` command uses:

    import shaker
    scene = shaker.Scene("default", {"N": 500, "Gamma": 2})
    summary = shaker.run(scene, backend="ed")          # as `shaker run --json` prints it
    sim = shaker.Simulation(scene)                      # or step a backend by hand
    sim.advance(10); state = sim.state()                # numpy arrays: x, y, z, vx, ..., plate_phase

`shaker.reader` reads run directories, sweeps and phase diagrams into numpy arrays; `shaker.trajectory`
writes a run's snapshots as one GSD file.
"""
from ._shaker import (InputError, IntegrityError, Scene, Simulation, __version__, initial_state, keys, laws,
                      read_state, run)
from . import reader, trajectory

__all__ = ["Scene", "Simulation", "run", "laws", "keys", "initial_state", "read_state", "reader",
           "trajectory", "InputError", "IntegrityError", "__version__"]
