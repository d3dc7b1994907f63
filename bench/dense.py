#!/usr/bin/python3
"""Dense arrays and disc packings with the default options (issue 13's table).

The array family (`nanoplan generate --layout array`): a G x G trap grid, each trap loaded with
probability P, the centred block with 10 % more atoms expected than sites as destinations, the
interference distance a fraction of the spacing. For each: status, steps, how many of them push
an atom that started on a site (`stats.moved_in_place`), the clearing moves, `planning_ms` and
the whole process; with the defaults (the trap-grid stage) and, up to 30 x 30, with `--lattice
false` (the general pipeline) beside it; then the 100 x 100 grid at load 0.55 (the issue's
target) and the 200 x 200 one. Then `--layout discs --density 0.4`, seeds 1 to 10. Every plan is checked with
`nanoplan verify`. Writes a markdown table to the path given; NANOPLAN_BENCH_QUICK=1 runs the
small sizes only.

    dense.py BIN_DIR OUT.md
"""
import json
import os
import subprocess
import sys
import tempfile
import time

bin_dir, out_md = sys.argv[1], sys.argv[2]
nanoplan = os.path.join(bin_dir, "nanoplan")
quick = os.environ.get("NANOPLAN_BENCH_QUICK") == "1"
work = tempfile.mkdtemp(prefix="nanoplan-dense-")


def plan(generate_args, name, plan_args=()):
    scene, out = os.path.join(work, name + ".json"), os.path.join(work, name + ".plan.json")
    subprocess.run([nanoplan, "generate", *generate_args, "-o", scene], check=True)
    t0 = time.perf_counter()
    subprocess.run([nanoplan, "plan", scene, "-o", out, *plan_args], capture_output=True)
    wall = time.perf_counter() - t0
    verdict = subprocess.run([nanoplan, "verify", scene, out], capture_output=True, text=True)
    if verdict.returncode != 0:
        sys.exit(f"dense.py: {name}: the verifier rejects the plan: {verdict.stdout}")
    with open(scene) as f:
        s = json.load(f)
    with open(out) as f:
        p = json.load(f)
    return s, p, wall


rows = ["| scene | atoms / sites | planned by | status | steps | pushes of atoms in place | "
        "clearing moves | planning_ms | process |", "|---|---:|---|---|---:|---:|---:|---:|---:|"]


def row(what, s, p, wall, by):
    st = p["stats"]
    rows.append(f"| {what} | {len(s['objects'])} / {len(s['destinations'])} | {by} | "
                f"{p['status']} | {len(p['steps'])} | {st['moved_in_place']} | "
                f"{st['clearing_moves']} | {st['planning_ms']:.1f} | {wall:.2f} s |")
    print(rows[-1], file=sys.stderr)


grids = [10, 20, 30] if quick else [10, 20, 30, 50]
for grid in grids:
    for load in (0.5, 0.7):
        for factor in (0.5, 0.75, 1.0):
            spacing = 8.0  # four radii of the default radius 2
            name = f"array-{grid}-{load}-{factor}"
            args = ["--layout", "array", "--grid", str(grid), "--load", str(load),
                    "--interference", str(factor * spacing), "--seed", "1"]
            what = f"array {grid}x{grid}, load {load}, interference {factor} spacing"
            s, p, wall = plan(args, name)
            row(what, s, p, wall, "defaults" if p["stats"]["lattice_pushes"] else "defaults "
                "(general pipeline)")
            if grid <= 30:
                s, p, wall = plan(args, name + "-general", ["--lattice", "false"])
                row(what, s, p, wall, "`--lattice false`")
if not quick:
    for grid in (100, 200):
        for factor in (0.5, 1.0):
            args = ["--layout", "array", "--grid", str(grid), "--load", "0.55", "--interference",
                    str(factor * 8.0), "--seed", "1"]
            s, p, wall = plan(args, f"array-{grid}-{factor}")
            row(f"array {grid}x{grid}, load 0.55, interference {factor} spacing", s, p, wall,
                "defaults")
ok = 0
for seed in range(1, 11):
    s, p, wall = plan(["--layout", "discs", "--density", "0.4", "--seed", str(seed)], f"discs-{seed}")
    ok += p["status"] == "ok"
    row(f"discs, density 0.4, seed {seed}", s, p, wall, "defaults")
rows.append(f"\nDisc packings at density 0.4: {ok} of 10 ok.")
with open(out_md, "w") as f:
    f.write("\n".join(rows) + "\n")
