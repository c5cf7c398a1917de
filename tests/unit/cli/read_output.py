"""Reads a fedem-run output with h5py and checks its layout (used by output_layout_test)."""
import sys

import h5py


def main(path):
    with h5py.File(path, "r") as f:
        assert f.attrs["format"] in ("fedem-output", b"fedem-output"), f.attrs["format"]
        series = f["series"]
        lengths = {name: series[name].shape[0] for name in series}
        assert len(set(lengths.values())) == 1, lengths
        for name in series:
            assert "units" in series[name].attrs, name
            assert series[name].maxshape == (None,), name
        t = series["time"][:]
        assert all(b >= a for a, b in zip(t, t[1:])), "time must not decrease"
        n_stages = f["stages/converged"].shape[0]
        snaps = list(f["snapshots"])
        n_particles = f["snapshots"][snaps[-1]]["particles/position"].shape[0]
        assert f["summary"].attrs["stages"] == n_stages
        print(f"stages {n_stages} snapshots {len(snaps)} particles {n_particles}")


if __name__ == "__main__":
    main(sys.argv[1])
