#!/usr/bin/python3
"""nanoplan's Hungarian solver against scipy.optimize.linear_sum_assignment on the very same
instances (written by make_assignment_instances). Each time is the median of three solves (one
at 5000 x 5000), the solver call alone. Checks that the optima agree to 1e-9 relative, and that `nanoplan assign`
on the text format finds the same optimum for the smaller instances."""
import json, os, subprocess, sys, tempfile, time

import numpy as np
from scipy.optimize import linear_sum_assignment

bin_dir, out_md = sys.argv[1], sys.argv[2]
quick = os.environ.get("NANOPLAN_BENCH_QUICK") == "1"
cases = []
for family in ["uniform", "clustered", "lattice", "forbidden30"]:
    for d in ([100, 500, 1000] if quick else [100, 500, 1000, 2000, 5000]):
        if d == 5000 and family == "lattice":
            continue  # about three minutes per solver alone: keeps a full run near 15 minutes
        cases.append((family, d, d))
        if d <= 2500:
            cases.append((family, d, 2 * d))  # n = 2d: objects twice the destinations

rows = []
tmp = tempfile.mkdtemp(prefix="nanoplan-assign-")
for family, d, n in cases:
    binf, txt = os.path.join(tmp, "m.bin"), os.path.join(tmp, "m.txt")
    args = [os.path.join(bin_dir, "make_assignment_instances"), family, str(d), str(n), "7", binf]
    if d <= 500:
        args.append(txt)
    ours = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    raw = np.fromfile(binf, dtype=np.int64, count=2)
    m = np.fromfile(binf, dtype=np.float64, offset=16).reshape(int(raw[0]), int(raw[1]))
    times = []
    for _ in range(1 if d >= 5000 else 3):
        t0 = time.perf_counter()
        r, c = linear_sum_assignment(m)
        times.append(time.perf_counter() - t0)
    times.sort()
    median = times[len(times) // 2]
    peer = float(m[r, c].sum())
    agree = abs(peer - ours["cost"]) <= 1e-9 * max(1.0, abs(peer))
    cli = ""
    if d <= 500:
        res = subprocess.run([os.path.join(bin_dir, "nanoplan"), "assign", txt], capture_output=True, text=True)
        cli_cost = json.loads(res.stdout)["cost"]
        cli = "yes" if abs(cli_cost - peer) <= 1e-9 * max(1.0, abs(peer)) else "NO"
    rows.append((family, n, d, ours["seconds"], median, ours["seconds"] / median, agree, cli))
    print(f"{family:12s} {n:5d} x {d:5d}  nanoplan {ours['seconds']:.4f} s  scipy {median:.4f} s  "
          f"ratio {ours['seconds'] / median:.2f}  optima agree: {agree}", flush=True)
    os.remove(binf)
    if os.path.exists(txt):
        os.remove(txt)

with open(out_md, "w") as f:
    f.write("| family | objects x destinations | nanoplan (s) | scipy (s) | ratio | optima agree | `nanoplan assign` agrees |\n")
    f.write("|---|---|---|---|---|---|---|\n")
    for family, n, d, ours, peer, ratio, agree, cli in rows:
        f.write(f"| {family} | {n} x {d} | {ours:.4f} | {peer:.4f} | {ratio:.2f} | {'yes' if agree else 'NO'} | {cli or '-'} |\n")
if not all(r[6] for r in rows):
    sys.exit("optima disagree")
