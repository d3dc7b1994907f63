#!/usr/bin/python3
"""The planner's whole assignment stage on geometric instances against
scipy.optimize.linear_sum_assignment on their Euclidean matrices, in the same run.

- Uniform scenes without obstacles (`nanoplan generate --layout uniform --obstacles 0`), planned
  with `--cost length`: nanoplan's time is `stats.assignment_ms` (candidates, certification,
  re-solves; the solver picks itself, `auto`), scipy's the `linear_sum_assignment` call alone on
  the precomputed matrix. The optima must agree to 1e-9 relative: the assignment's push length
  is the plan's push cost less what cycle resolution added (no detours without obstacles).
- The reference scene uniform-1000x1000-100obs: the whole `nanoplan plan` process (wall clock)
  against scipy's solve of its 1000 x 1000 Euclidean matrix.

Medians of three. Writes a markdown table to the path given."""
import json, os, subprocess, sys, tempfile, time

import numpy as np
from scipy.optimize import linear_sum_assignment

bin_dir, out_md = sys.argv[1], sys.argv[2]
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
quick = os.environ.get("NANOPLAN_BENCH_QUICK") == "1"
nanoplan = os.path.join(bin_dir, "nanoplan")
tmp = tempfile.mkdtemp(prefix="nanoplan-geometric-")


def median(xs):
    xs = sorted(xs)
    return xs[len(xs) // 2]


def euclidean(scene):
    o = np.array([x["at"] for x in scene["objects"]], dtype=np.float64)
    d = np.array([x["at"] for x in scene["destinations"]], dtype=np.float64)
    return np.hypot(d[:, None, 0] - o[None, :, 0], d[:, None, 1] - o[None, :, 1])


def scipy_solve(m):
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        r, c = linear_sum_assignment(m)
        times.append(time.perf_counter() - t0)
    return median(times), float(m[r, c].sum())


def plan(path, *extra):
    out = os.path.join(tmp, "p.json")
    t0 = time.perf_counter()
    subprocess.run([nanoplan, "plan", path, "-o", out, *extra], check=True, capture_output=True)
    wall = time.perf_counter() - t0
    with open(out) as f:
        return wall, json.load(f)


rows = []
for n in [1000, 2000] if quick else [1000, 2000, 5000]:
    path = os.path.join(tmp, f"u{n}.json")
    subprocess.run([nanoplan, "generate", "--layout", "uniform", "--objects", str(n),
                    "--obstacles", "0", "--seed", "7", "-o", path], check=True)
    with open(path) as f:
        scene = json.load(f)
    peer_s, peer_cost = scipy_solve(euclidean(scene))
    runs = [plan(path, "--cost", "length") for _ in range(3)]
    ours_s = median([p["stats"]["assignment_ms"] for _, p in runs]) / 1000
    p = runs[0][1]
    assert p["stats"]["repair_rounds"] == 0  # the repair loop would change pushes too
    ours_cost = p["cost"]["push"] - p["stats"].get("extra_push_length", 0)
    agree = abs(ours_cost - peer_cost) <= 1e-9 * peer_cost
    rows.append((f"uniform {n} + {n}, no obstacles", "assignment stage", ours_s, peer_s, agree))
    print(f"uniform {n}: nanoplan assignment {ours_s:.3f} s  scipy {peer_s:.3f} s  "
          f"speedup {peer_s / ours_s:.1f}x  optima agree: {agree}", flush=True)

reference = os.path.join(root, "tests", "data", "reference", "uniform-1000x1000-100obs.json")
with open(reference) as f:
    peer_s, _ = scipy_solve(euclidean(json.load(f)))
walls = [plan(reference)[0] for _ in range(3)]
rows.append(("uniform-1000x1000-100obs", "whole `nanoplan plan` process", median(walls), peer_s, None))
print(f"reference 1000 x 1000 + 100 obstacles: whole process {median(walls):.3f} s  "
      f"scipy {peer_s:.3f} s  ratio {median(walls) / peer_s:.2f}", flush=True)

with open(out_md, "w") as f:
    f.write("| instance | nanoplan timed | nanoplan (s) | scipy (s) | scipy / nanoplan | optima agree |\n")
    f.write("|---|---|---|---|---|---|\n")
    for name, what, ours, peer, agree in rows:
        f.write(f"| {name} | {what} | {ours:.3f} | {peer:.3f} | {peer / ours:.1f} | "
                f"{'-' if agree is None else 'yes' if agree else 'NO'} |\n")
if not all(r[4] in (None, True) for r in rows):
    sys.exit("optima disagree")
