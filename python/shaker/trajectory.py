"""A run's snapshots as one GSD file, HOOMD-blue's trajectory format (OVITO, freud and python3-gsd read it).

    python3 -m shaker.trajectory RUN_DIR [--out FILE]      # RUN_DIR/trajectory.gsd by default

    from shaker import trajectory
    trajectory.to_gsd("run")                               # the same from Python

The snapshots are those `shaker run --snapshot-every C --out RUN_DIR` wrote (snapshot_*.xyz, or the frames of
trajectory.xyz under --trajectory). Units stay SI (m, m/s). HOOMD boxes are centred on the origin, so x and y
are shifted by -L/2 and z (the height above the plate's rest position) by -Lz/2, Lz the largest third
lattice vector of the XYZ frames, the same in every frame; `log/shaker/z_offset` holds that shift. Each frame's step is its cycle; its time, the plate
height and the spins are kept under `log/shaker/`. Needs python3-gsd (Debian: apt-get install python3-gsd).
"""
import argparse
import glob
import os
import sys

import numpy as np

from . import reader


def frames(run_dir):
    """The run's snapshot frames in time order, as read by reader.read_xyz."""
    files = sorted(glob.glob(os.path.join(run_dir, "snapshot_*.xyz")))
    if files:
        return [reader.read_xyz(f) for f in files]
    path = os.path.join(run_dir, "trajectory.xyz")
    if not os.path.exists(path):
        raise FileNotFoundError(f"{run_dir}: no snapshot_*.xyz or trajectory.xyz (run with --snapshot-every)")
    return reader.read_xyz_frames(path)


def _field(frame, key, default):
    for part in frame["comment"].replace('"', " ").split():
        if part.startswith(key + "="):
            return part.split("=", 1)[1]
    return default


def to_gsd(run_dir, path=None):
    """Writes the run's snapshots to one GSD file (default RUN_DIR/trajectory.gsd); returns its path."""
    import gsd.hoomd  # optional dependency: python3-gsd

    path = path or os.path.join(run_dir, "trajectory.gsd")
    snapshots = frames(run_dir)
    frame_type = getattr(gsd.hoomd, "Frame", None) or gsd.hoomd.Snapshot  # Snapshot before gsd 2.8
    # One box height for every frame: the tallest frame's (the XYZ files frame each one to its highest sphere).
    lz = max(float(s["comment"].split('Lattice="')[1].split('"')[0].split()[8]) for s in snapshots)
    partial = path + ".partial"
    with gsd.hoomd.open(name=partial, mode="wb") as out:
        for s in snapshots:
            f = frame_type()
            f.configuration.step = int(float(_field(s, "Cycle", "0")))
            f.configuration.box = [s["box"], s["box"], lz, 0, 0, 0]
            f.configuration.dimensions = 3
            n = len(s["x"])
            f.particles.N = n
            f.particles.types = ["sphere"]
            f.particles.typeid = np.zeros(n, dtype=np.uint32)
            f.particles.diameter = np.full(n, 2 * s["radius"], dtype=np.float32)
            f.particles.position = np.column_stack(
                [s["x"] - s["box"] / 2, s["y"] - s["box"] / 2, s["z"] - lz / 2]).astype(np.float32)
            f.particles.velocity = np.column_stack([s["vx"], s["vy"], s["vz"]]).astype(np.float32)
            f.log["shaker/time"] = np.array([s["time"]])
            f.log["shaker/plate_height"] = np.array([float(_field(s, "plate_height", "nan"))])
            f.log["shaker/z_offset"] = np.array([lz / 2])
            f.log["shaker/spin"] = np.column_stack([s["wx"], s["wy"], s["wz"]])
            f.log["shaker/id"] = s["id"].astype(np.int64)
            out.append(f)
    os.replace(partial, path)
    return path


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m shaker.trajectory", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run_dir")
    p.add_argument("--out", default=None, help="the GSD file (default RUN_DIR/trajectory.gsd)")
    a = p.parse_args(argv)
    try:
        written = to_gsd(a.run_dir, a.out)
    except ImportError:
        print("shaker.trajectory: python3-gsd is not installed (Debian: apt-get install python3-gsd)",
              file=sys.stderr)
        return 2
    except (OSError, ValueError, IndexError) as e:
        print(f"shaker.trajectory: {e}", file=sys.stderr)
        return 2
    print(f"wrote {written}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
