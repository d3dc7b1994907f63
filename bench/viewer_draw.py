#!/usr/bin/python3
"""The viewer's step-change time in a real browser (issue 18: at 10,000 pushes a step change
draws in <= 50 ms).

Plans a uniform scene of N objects and N destinations (no obstacles), writes its viewer page
with `nanoplan view`, and opens it in Debian's headless chromium at `#bench=1`: the page jumps
to 200 pseudo-random steps itself and reports the median and the largest step-change time
(applying the steps between, then one draw, pixels included: the page reads a pixel back
inside the timing, so the rasteriser's work is counted) and its 95th percentile in data-
attributes, read back with --dump-dom. For scale it also times identical work 200 times (the
draw of one step, again and again, pixels included): how far those times spread is the
browser's and the machine's own noise. Five page loads per size; the table gives the median of
their medians and of their 95th percentiles, the largest of each load, and the identical
work's median and largest.

    viewer_draw.py NANOPLAN_BINARY OUT.md
"""
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

binary, out_md = sys.argv[1], sys.argv[2]
quick = os.environ.get("NANOPLAN_BENCH_QUICK") == "1"
sizes = [1000] if quick else [1000, 10000]
chromium = shutil.which("chromium")
if not chromium:
    sys.exit("viewer_draw.py: chromium is not installed (tools/setup installs it)")
work = tempfile.mkdtemp()
rows = ["| pushes | page size | step change: median | 95th percentile | largest, per page load | "
        "identical work: median | largest |",
        "|---:|---:|---:|---:|---:|---:|---:|"]
for n in sizes:
    scene, plan, page = (os.path.join(work, f"u{n}.{ext}") for ext in ("json", "plan.json", "html"))
    subprocess.run([binary, "generate", "--layout", "uniform", "--objects", str(n),
                    "--destinations", str(n), "--obstacles", "0", "--seed", "1", "-o", scene],
                   check=True)
    subprocess.run([binary, "plan", scene, "-o", plan], check=True)
    subprocess.run([binary, "view", scene, plan, "-o", page], check=True)
    medians, p95, worst, fixed, fixed_worst = [], [], [], [], []
    for _ in range(5):
        dom = subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu",
                              "--window-size=1200,800", "--virtual-time-budget=60000",
                              "--dump-dom", f"file://{page}#bench=1"],
                             capture_output=True, text=True, timeout=600).stdout
        attrs = dict(re.findall(r'data-([a-z0-9-]+)="([^"]*)"', re.search(r"<body([^>]*)>", dom).group(1)))
        medians.append(float(attrs["bench-median-ms"]))
        p95.append(float(attrs["bench-p95-ms"]))
        worst.append(float(attrs["bench-max-ms"]))
        fixed.append(float(attrs["bench-fixed-median-ms"]))
        fixed_worst.append(float(attrs["bench-fixed-max-ms"]))
    rows.append(f"| {n:,} | {os.path.getsize(page) / 1e6:.1f} MB | "
                f"{statistics.median(medians):.1f} ms | {statistics.median(p95):.1f} ms | "
                f"{', '.join(f'{w:.0f}' for w in worst)} ms | {statistics.median(fixed):.1f} ms | "
                f"{max(fixed_worst):.1f} ms |")
    print(rows[-1], file=sys.stderr)
shutil.rmtree(work)
with open(out_md, "w") as f:
    f.write("\n".join(rows) + "\n")
