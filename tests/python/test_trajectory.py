"""The GSD trajectory (shaker.trajectory) read back with python3-gsd against the run's extended XYZ frames."""
import os
import subprocess

import numpy as np
import pytest

from shaker import reader, trajectory

gsd_hoomd = pytest.importorskip("gsd.hoomd")
SHAKER = os.environ["SHAKER_BINARY"]
RUN = ["--set", "N=200", "--set", "equilibrate_cycles=2", "--set", "average_cycles=4", "--snapshot-every", "2"]


@pytest.mark.parametrize("gathered", [False, True])
def test_gsd_frames_equal_the_xyz_frames(tmp_path, gathered):
    out = str(tmp_path / "run")
    subprocess.run([SHAKER, "run", "default", "--quiet", *RUN, "--out", out] + (["--trajectory"] if gathered else []),
                   check=True, capture_output=True)
    written = trajectory.to_gsd(out)
    xyz = trajectory.frames(out)
    assert len(xyz) == 3  # snapshots at cycles 2, 4 and 6
    with gsd_hoomd.open(written, mode="rb") as f:
        assert len(f) == len(xyz)
        for frame, s in zip(f, xyz):
            box = frame.configuration.box
            assert box[0] == pytest.approx(s["box"], rel=1e-6) and box[1] == box[0]
            assert frame.particles.N == 200 and list(frame.particles.types) == ["sphere"]
            assert np.allclose(frame.particles.diameter, 2 * s["radius"], rtol=1e-6)
            lz = box[2]
            pos = np.asarray(frame.particles.position, dtype=float)
            # float32 storage: an absolute error of a few 1e-9 m on a box of 0.07 m
            assert np.max(np.abs(pos[:, 0] + s["box"] / 2 - s["x"])) < 1e-8
            assert np.max(np.abs(pos[:, 1] + s["box"] / 2 - s["y"])) < 1e-8
            assert np.max(np.abs(pos[:, 2] + lz / 2 - s["z"])) < 1e-8
            vel = np.asarray(frame.particles.velocity, dtype=float)
            assert np.allclose(vel, np.column_stack([s["vx"], s["vy"], s["vz"]]), rtol=1e-6, atol=1e-9)
            assert frame.log["shaker/time"][0] == s["time"]
    # The frames are at the snapshot cycles, in order.
    with gsd_hoomd.open(written, mode="rb") as f:
        assert [frame.configuration.step for frame in f] == [2, 4, 6]


def test_no_snapshots_is_a_clear_error(tmp_path):
    out = str(tmp_path / "bare")
    subprocess.run([SHAKER, "run", "default", "--quiet", "--set", "N=200", "--set", "equilibrate_cycles=1",
                    "--set", "average_cycles=1", "--out", out], check=True, capture_output=True)
    r = subprocess.run(["/usr/bin/python3", "-m", "shaker.trajectory", out], capture_output=True, text=True,
                       env=dict(os.environ))
    assert r.returncode == 2
    assert "no snapshot_*.xyz or trajectory.xyz" in r.stderr
    assert not os.path.exists(os.path.join(out, "trajectory.gsd"))
