"""What rendering from Python costs over rendering from C (issue 12: <= 2% for a
1 MP frame of 1M particles). Not a unit test: run it by hand on a quiet machine.

    python3 python/benchmarks/overhead.py [--rbfrender build/tools/rbfrender]
        [--n 1000000] [--size 1024] [--frames 5] [--rounds 3]

The scene is rbfbench's peer preset (1M particles uniform in the unit cube,
r = 0.005, sigma = 3, dt = r, alpha_ext = 0.99, 1024 x 1024, one field). Each
round renders `frames` frames with rbfrender (the C tool: one process, one
framebuffer reused; its per-frame time is rbf_render_stats.ms, the first frame
dropped as it also counts work) and `frames` frames with Scene.render (wall time
of the whole call: argument conversion, framebuffer allocation, GIL release,
wrapping the image), alternating, so load drifts hit both. Prints medians and
  python_wall / c_frame - 1      (Python against the C tool)
  python_wall / python_c_ms - 1  (the binding's own cost in the same process:
                                  the call's wall time over the library's frame time)."""
import argparse
import json
import os
import pathlib
import re
import statistics
import subprocess
import tempfile
import time

import numpy as np

import rbfvol


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    repo = pathlib.Path(__file__).resolve().parents[2]
    ap.add_argument("--rbfrender", default=str(repo / "build" / "tools" / "rbfrender"))
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--size", type=int, default=1024)
    ap.add_argument("--frames", type=int, default=5)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--threads", type=int, default=0)
    a = ap.parse_args()

    r = 0.005
    xyz = np.random.default_rng(1).random((a.n, 3), dtype=np.float32)
    cam = rbfvol.Camera.look_at((0.5, 0.5, 2.2), (0.5, 0.5, 0.5), fovy=40)
    tf = rbfvol.colormap("viridis", 0.0, 1.0, 0.0, 60.0)
    params = dict(dt=r, sigma=3.0, alpha_ext=0.99, threads=a.threads)
    scene = rbfvol.Scene(xyz, radii=r)

    tmp = pathlib.Path(tempfile.mkdtemp(prefix="rbfvol_overhead_"))
    rbfvol.write_rbfp(tmp / "p.rbfp", xyz, r)
    desc = {"version": 1, "scene": {"file": str(tmp / "p.rbfp"), "format": "raw"},
            "camera": {"projection": "perspective", "eye": list(cam.eye), "look_at": list(cam.target),
                       "up": list(cam.up), "fovy": cam.fovy, "height": cam.height},
            "transfer_functions": [{"points": [{"x": float(p[0]), "rgba": [float(c) for c in p[1:]]}
                                               for p in tf.points]}],
            "render": dict(width=a.size, height=a.size, **params), "output": ""}
    (tmp / "s.json").write_text(json.dumps(desc))

    c_frames, py_wall, py_c = [], [], []
    img = scene.render(cam, tf, a.size, a.size, **params)  # warm-up
    for rnd in range(a.rounds):
        out = subprocess.run([a.rbfrender, "--scene-file", str(tmp / "s.json"), "--frames",
                              str(a.frames + 1)], capture_output=True, text=True, check=True).stdout
        ms = [float(m[1]) for m in re.findall(r"^frame (\d+)\s+([0-9.]+) ms", out, re.M)]
        c_frames += ms[1:]
        for _ in range(a.frames):
            t0 = time.perf_counter()
            img, st = scene.render(cam, tf, a.size, a.size, return_stats=True, **params)
            py_wall.append(1e3 * (time.perf_counter() - t0))
            py_c.append(st["ms"])
        del img
        print(f"round {rnd + 1}: C {statistics.median(ms[1:]):.1f} ms, Python "
              f"{statistics.median(py_wall[-a.frames:]):.1f} ms wall "
              f"({statistics.median(py_c[-a.frames:]):.1f} ms in rbf_render)", flush=True)

    c, w, pc = (statistics.median(x) for x in (c_frames, py_wall, py_c))
    print(f"\n{a.n} particles, {a.size} x {a.size}, isa {st['isa']}, threads {st['threads']}, "
          f"load {os.getloadavg()[0]:.2f}")
    print(f"C (rbfrender) median frame   {c:.1f} ms  (min {min(c_frames):.1f}, n={len(c_frames)})")
    print(f"Python render() median wall  {w:.1f} ms  (min {min(py_wall):.1f}, n={len(py_wall)})")
    print(f"  of which in rbf_render     {pc:.1f} ms")
    print(f"Python / C - 1               {100 * (w / c - 1):+.2f}%   (min/min {100 * (min(py_wall) / min(c_frames) - 1):+.2f}%)")
    print(f"binding's own cost           {100 * (w / pc - 1):+.2f}%   ({w - pc:.2f} ms per call)")


if __name__ == "__main__":
    main()
