#!/usr/bin/python3
"""Test of hywave_io.read_vtu on frames the CLI writes: the same short run with
output.compression zlib and none must read back to identical arrays, and a run with a subset of
output.fields must hold exactly those arrays.

  test_hywave_io.py HYWAVE_BINARY
"""

import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hywave_io  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(binary, outdir, *sets):
    args = [binary, "run", os.path.join(ROOT, "examples", "dambreak.yaml"), "-o", outdir,
            "--threads", "1", "--set", "spacing=0.04", "--set", "time.end=0.02"]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return hywave_io.read_pvd(os.path.join(outdir, "particles.pvd"))


def main():
    binary = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        zlib_frames = run(binary, os.path.join(tmp, "zlib"), "output.compression=zlib")
        raw_frames = run(binary, os.path.join(tmp, "raw"), "output.compression=none")
        assert len(zlib_frames) == len(raw_frames) >= 2, (zlib_frames, raw_frames)
        for (tz, pz), (tr, pr) in zip(zlib_frames, raw_frames):
            assert tz == tr
            a, b = hywave_io.read_vtu(pz), hywave_io.read_vtu(pr)
            with open(pz, "rb") as f:
                assert b'compressor="vtkZLibDataCompressor"' in f.read(4096)
            assert a.time == b.time
            assert np.array_equal(a.points, b.points)
            assert sorted(a.arrays) == sorted(b.arrays) == sorted(
                ["velocity", "pressure", "kind", "number_density", "free_surface", "id", "group"])
            for name in a.arrays:
                assert np.array_equal(a[name], b[name]), name
        assert os.path.getsize(zlib_frames[-1][1]) < 0.8 * os.path.getsize(raw_frames[-1][1])
        few = run(binary, os.path.join(tmp, "few"), "output.fields=[kind, pressure]")
        fr = hywave_io.read_vtu(few[-1][1])
        assert sorted(fr.arrays) == ["kind", "pressure"], fr
        assert len(fr["pressure"]) == len(fr.points)
    print("1 passed, 0 failed")


if __name__ == "__main__":
    main()
