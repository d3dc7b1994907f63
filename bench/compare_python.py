#!/usr/bin/python3
"""The Python package's overhead over the C++ it calls, in one run (issue 17's targets).

1. `nanoplan.plan()` of the 400-site trap array (30 x 30 grid, load 0.5, the centred 20 x 20
   block, interference one spacing): the call's wall time against the plan's own
   `stats.planning_ms`, measured inside the C++ call; the difference is what the binding adds
   (options, releasing the GIL, the result). Also the time `nanoplan.scene()` takes to build the
   scene from numpy arrays (not part of `plan()`).
2. 100,000 `CSpace.segments_are_safe` queries in one call against the bare C++ loop over the
   same segments (`_segments_loop_seconds`), on the obstacles of the reference scene
   uniform-1000x1000-100obs.

Medians of repeated runs. Writes a markdown table to the path given; PYTHONPATH must hold the
package (bench/run sets it)."""
import json
import os
import statistics
import sys
import time

import numpy as np

import nanoplan

out_md = sys.argv[1]
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
quick = os.environ.get("NANOPLAN_BENCH_QUICK") == "1"
repeats = 5 if quick else 21

rng = np.random.default_rng(1)
grid, block, spacing = 30, 20, 4.0
atoms = np.argwhere(rng.random((grid, grid)) < 0.5) * spacing
lo = (grid - block) // 2
bi, bj = np.meshgrid(np.arange(lo, lo + block), np.arange(lo, lo + block), indexing="ij")
sites = np.column_stack([bi.ravel(), bj.ravel()]) * spacing

build_s, wall_ms, inner_ms = [], [], []
for _ in range(repeats):
    t = time.perf_counter()
    scene = nanoplan.scene(atoms, sites, radius=1.0, interference=spacing)
    build_s.append(time.perf_counter() - t)
    t = time.perf_counter()
    p = nanoplan.plan(scene)
    wall_ms.append((time.perf_counter() - t) * 1e3)
    inner_ms.append(p.stats["planning_ms"])
overheads = [w - i for w, i in zip(wall_ms, inner_ms)]

ref = nanoplan.load_scene(os.path.join(root, "tests/data/reference/uniform-1000x1000-100obs.json"))
arrays = ref.arrays()
cs = nanoplan.CSpace([poly for _, poly, _ in arrays["obstacles"]],
                     [c for _, _, c in arrays["obstacles"]])
lo_xy, hi_xy = arrays["objects"].min(axis=0), arrays["objects"].max(axis=0)
P = rng.uniform(lo_xy, hi_xy, size=(100000, 2))
Q = P + rng.normal(scale=(hi_xy - lo_xy).max() / 50, size=P.shape)
call_s, loop_s = [], []
for _ in range(max(3, repeats // 3)):
    t = time.perf_counter()
    safe = cs.segments_are_safe(P, Q)
    call_s.append(time.perf_counter() - t)
    loop_s.append(cs._segments_loop_seconds(P, Q))

med = statistics.median
rows = [
    ("`plan()` of the 400-site array: wall time of the call", f"{med(wall_ms):.2f} ms"),
    ("the same plan's `stats.planning_ms` (inside C++)", f"{med(inner_ms):.2f} ms"),
    ("binding overhead (median of per-run differences)", f"{med(overheads):.3f} ms"),
    ("`scene()` from the two arrays (458 atoms, 400 sites)", f"{med(build_s) * 1e3:.2f} ms"),
    ("100,000 `segments_are_safe` in one call", f"{med(call_s) * 1e3:.1f} ms"),
    ("the bare C++ loop over the same segments", f"{med(loop_s) * 1e3:.1f} ms"),
    ("call / loop", f"{med(call_s) / med(loop_s):.3f}"),
    ("segments found safe", f"{int(safe.sum())} of {len(safe)}"),
]
with open(out_md, "w") as f:
    f.write("| measure | median |\n|---|---|\n")
    for name, value in rows:
        f.write(f"| {name} | {value} |\n")
print(open(out_md).read())
