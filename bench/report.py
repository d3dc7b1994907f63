#!/usr/bin/python3
"""Turns the raw benchmark JSON of bench/run into results.md and scaling.png."""
import json, math, os, platform, subprocess, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

out, machine = sys.argv[1], sys.argv[2]
raw = os.path.join(out, "raw")
STAGES = ["cspace_ms", "direct_graph_ms", "assignment_ms", "path_finding_ms", "sequencing_ms"]


def load(name):
    with open(os.path.join(raw, name)) as f:
        return json.load(f)["benchmarks"]


def fit(xs, ys):
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx else float("nan")


planner = {}
for b in load("planner.json"):
    layout, n = b["label"].split()
    planner.setdefault(layout, []).append((int(n), b))
lines = [f"# nanoplan benchmarks on `{machine}`", "",
         f"Machine: {platform.processor() or machine}, {os.cpu_count()} cores, {platform.system()} "
         f"{platform.release()}. Produced by `bench/run`; times are single runs of a noisy shared "
         "machine, ratios are measured in one run.", "",
         "## End to end (nanoplan generate scenes; objects = destinations, except lattice: d = n/3)", "",
         "| layout | objects | obstacles | status | total (ms) | C-space | direct graph | assignment | path finding | sequencing | dominant stage |",
         "|---|---|---|---|---|---|---|---|---|---|---|"]
exponents = {}
fig, axes = plt.subplots(1, len(planner), figsize=(5 * len(planner), 4.2), squeeze=False)
for ax, (layout, runs) in zip(axes[0], sorted(planner.items())):
    runs.sort()
    ns = [n for n, _ in runs]
    for n, b in runs:
        stages = {s: b.get(s, 0.0) for s in STAGES}
        dominant = max(stages, key=stages.get).replace("_ms", "")
        obstacles = {"uniform": max(10, n // 10), "cups": max(4, n // 10)}.get(layout, "-")
        lines.append(f"| {layout} | {n} | {obstacles} | {'ok' if b.get('ok', 0) else 'infeasible'} | "
                     f"{b['real_time']:.1f} | " + " | ".join(f"{stages[s]:.1f}" for s in STAGES) + f" | {dominant} |")
    total = [b["real_time"] for _, b in runs]
    e = fit(ns, total)
    exponents[layout] = e
    ax.loglog(ns, total, "k-o", label=f"total (n^{e:.2f})")
    for s in STAGES:
        ys = [max(b.get(s, 0.0), 1e-3) for _, b in runs]
        ax.loglog(ns, ys, "--.", label=f"{s[:-3]} (n^{fit(ns, ys):.2f})")
    ax.set_title(f"{layout}")
    ax.set_xlabel("objects")
    ax.set_ylabel("ms")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
fig.suptitle(f"nanoplan scaling on {machine} (fitted log-log exponents)")
fig.tight_layout()
fig.savefig(os.path.join(out, "scaling.png"), dpi=90)
lines += ["", "Fitted exponent of total time against objects: " +
          ", ".join(f"{k} {v:.2f}" for k, v in sorted(exponents.items())) + ".", ""]
under10 = [(n, layout) for layout, runs in planner.items() for n, b in runs if b["real_time"] < 10000 and b.get("ok", 0)]
if under10:
    lines.append("Largest scene planned ok in under 10 s: " + ", ".join(
        f"{layout} {max(n for n, l in under10 if l == layout)}" for layout in sorted({l for _, l in under10})) + ".")
lines += ["", "## Geometry stage (Google Benchmark)", "", "| benchmark | time (ms) | counters |", "|---|---|---|"]
for b in load("geometry.json"):
    extra = ", ".join(f"{k}={v:.0f}" for k, v in b.items() if k in ("nodes", "edges", "fallbacks", "items_per_second"))
    lines.append(f"| {b['name']} | {b['real_time']:.1f} | {extra} |")

def table_section(title, about, name):
    """A heading, what the table measures, and the markdown table a comparison script wrote."""
    with open(os.path.join(raw, name)) as f:
        return ["", "## " + title, "", about, "", f.read()]


lines += table_section(
    "Assignment: nanoplan against scipy.optimize.linear_sum_assignment",
    "Same instances (bench/instances.cpp), median of three solves each, the solver call alone; "
    "ratio = nanoplan / scipy (below 1: nanoplan faster).", "assignment.md")
lines += table_section(
    "Geometric assignment: the planner against scipy",
    "bench/compare_geometric.py: the planner's whole assignment stage (`stats.assignment_ms`: "
    "candidates, certification, re-solves) on uniform scenes, and the whole process on the "
    "reference scene, against scipy's `linear_sum_assignment` call alone on the same "
    "Euclidean matrix; medians of three in one run.", "geometric.md")
lines += table_section(
    "Order: the improver against the paper's nearest-next order",
    "bench/compare_order.py: the same pushes ordered both ways (travel ratio), the gap of "
    "each to the plan's `travel_lower_bound`, and the improver's time (`stats.order_ms`) "
    "against the rest of planning.", "order.md")
lines += table_section(
    "Re-planning after a failed push",
    "bench/replan.py: the reference scene with 900 of its 1,000 pushes applied and 10 % of the "
    "particles displaced by one to three radii (the rest within the tolerance): the whole "
    "`nanoplan replan` process and its `planning_ms` against planning the scene from scratch; "
    "medians of five in one run.", "replan.md")
lines += table_section(
    "Dense arrays and disc packings, default options",
    "bench/dense.py: the array family (`generate --layout array`, seed 1) by grid, load and "
    "interference, and the disc packings at density 0.4 (seeds 1 to 10); every plan verified.",
    "dense.md")
# Sections whose script may not have run (no Python package, no chromium).
optional_sections = [
    ("Python: the package's overhead over the C++ it calls",
     "bench/compare_python.py: `nanoplan.plan()` of the 400-site trap array against the "
     "plan's own `planning_ms`, and 100,000 `segments_are_safe` queries in one call "
     "against the bare C++ loop over the same segments; medians in one run.", "python.md"),
    ("Viewer: a step change in the browser",
     "bench/viewer_draw.py: the page `nanoplan view` writes, in headless chromium, timing "
     "200 jumps to random steps itself (apply the steps between, draw once, pixels "
     "included), then 200 identical draws of one step for the browser's own noise; five "
     "page loads per size.", "viewer.md"),
]
for title, about, name in optional_sections:
    if os.path.exists(os.path.join(raw, name)):
        lines += table_section(title, about, name)
with open(os.path.join(out, "results.md"), "w") as f:
    f.write("\n".join(lines) + "\n")
