#!/usr/bin/python3
"""The order improver against the paper's nearest-next order, over the same pushes, in one run.

Uniform scenes (`nanoplan generate --layout uniform`, a tenth as many obstacles as objects) of
200 to 2,000 pushes, three seeds each, and the reference scenes of tests/data, each planned
twice: `--order nearest_next` (the paper) and the default (`improved`). The pushes are the
same (only the order differs), so the travel ratio compares orders alone. Also reported: the
travel gap to the plan's `travel_lower_bound` (the predecessor-assignment bound), and the
improver's time (`stats.order_ms`) against the rest of planning. Writes a markdown table to the path given."""
import glob, json, os, subprocess, sys, tempfile

bin_dir, out_md = sys.argv[1], sys.argv[2]
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
quick = os.environ.get("NANOPLAN_BENCH_QUICK") == "1"
nanoplan = os.path.join(bin_dir, "nanoplan")
tmp = tempfile.mkdtemp(prefix="nanoplan-order-")


def plan(path, *extra):
    out = os.path.join(tmp, "p.json")
    rc = subprocess.run([nanoplan, "plan", path, "-o", out, *extra], capture_output=True).returncode
    assert rc in (0, 2), f"{path}: plan exit {rc}"  # 2: an honest infeasible plan
    with open(out) as f:
        p = json.load(f)
    subprocess.run([nanoplan, "verify", path, out], check=True, capture_output=True)
    return p


def compare(name, path):
    paper, ours = plan(path, "--order", "nearest_next"), plan(path)
    assert sorted(map(json.dumps, paper["steps"])) == sorted(map(json.dumps, ours["steps"])), name
    s = ours["stats"]
    improver_ms = s["order_ms"]
    rest_ms = s["planning_ms"] - s["order_ms"]
    bound = s.get("travel_lower_bound", 0)
    gap = lambda p: p["cost"]["travel"] / bound - 1 if bound > 0 else float("nan")
    ratio = ours["cost"]["travel"] / paper["cost"]["travel"] if paper["cost"]["travel"] else 1.0
    return [name, len(ours["steps"]), f"{paper['cost']['travel']:.6g}",
            f"{ours['cost']['travel']:.6g}", f"{ratio:.3f}", f"{gap(paper):.3f}",
            f"{gap(ours):.3f}", f"{improver_ms:.0f}", f"{rest_ms:.0f}",
            f"{improver_ms / rest_ms:.2f}" if rest_ms > 0 else "-"]


rows = []
sizes = [200, 1000] if quick else [200, 500, 1000, 2000]
for n in sizes:
    for seed in [1, 2, 3]:
        path = os.path.join(tmp, f"u{n}-{seed}.json")
        subprocess.run([nanoplan, "generate", "--layout", "uniform", "--objects", str(n),
                        "--obstacles", str(n // 10), "--seed", str(seed), "-o", path], check=True)
        rows.append(compare(f"uniform {n} seed {seed}", path))
        print(" | ".join(map(str, rows[-1])), file=sys.stderr)
for path in sorted(glob.glob(os.path.join(root, "tests", "data", "*.json")) + glob.glob(os.path.join(root, "tests", "data", "reference", "*.json"))):
    rows.append(compare(os.path.basename(path), path))
    print(" | ".join(map(str, rows[-1])), file=sys.stderr)

head = ["scene", "pushes", "travel, nearest-next", "travel, improved", "improved / nearest-next",
        "gap, nearest-next", "gap, improved", "improver ms", "rest of planning ms",
        "improver / rest"]
with open(out_md, "w") as f:
    f.write("| " + " | ".join(head) + " |\n|" + "---|" * len(head) + "\n")
    for r in rows:
        f.write("| " + " | ".join(map(str, r)) + " |\n")
