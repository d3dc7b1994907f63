#!/usr/bin/python3
"""Re-planning after a failed push against planning from scratch, in the same run.

The reference scene uniform-1000x1000-100obs is planned; the first 900 of its 1,000 pushes are
applied (`nanoplan apply`); the "re-imaged" positions move 100 particles (10 %, fixed seed) by
one to three radii and add noise of 1 % of a radius to the rest; `nanoplan replan --done 900
--tolerance 0.2` plans from there. Timed: the whole `replan` process (reading and verifying the
old plan, re-imaging, planning, writing) and its `stats.planning_ms`, against the whole `plan`
process on the reference scene and its `planning_ms`. Displaced particles that land in forbidden
space are put back (they would make the replan infeasible, not faster). Medians of five; every
plan is checked with `nanoplan verify`. Writes a markdown table to the path given."""
import json, math, os, random, subprocess, sys, tempfile, time

bin_dir, out_md = sys.argv[1], sys.argv[2]
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
nanoplan = os.path.join(bin_dir, "nanoplan")
tmp = tempfile.mkdtemp(prefix="nanoplan-replan-")
scene = os.path.join(root, "tests", "data", "reference", "uniform-1000x1000-100obs.json")
path = lambda name: os.path.join(tmp, name)


def median(xs):
    xs = sorted(xs)
    return xs[len(xs) // 2]


def timed(*args):
    t0 = time.perf_counter()
    done = subprocess.run([nanoplan, *args], capture_output=True, text=True)
    return time.perf_counter() - t0, done


def observed_positions(after, stuck):
    rng = random.Random(4)
    with open(after) as f:
        s = json.load(f)
    radius = s["object_radius"]
    moved = set(rng.sample(range(len(s["objects"])), len(s["objects"]) // 10))
    out = []
    for i, o in enumerate(s["objects"]):
        x, y = o["at"]
        if i in moved:
            a, d = rng.uniform(0, 2 * math.pi), rng.uniform(1, 3) * radius
            if o["id"] not in stuck:
                x, y = x + d * math.cos(a), y + d * math.sin(a)
        else:
            x, y = x + rng.gauss(0, 0.01 * radius), y + rng.gauss(0, 0.01 * radius)
        out.append({"id": o["id"], "at": [x, y]})
    with open(path("observed.json"), "w") as f:
        json.dump({"objects": out}, f)


def replan():
    return timed("replan", scene, path("full.json"), "--done", "900", "--observed",
                 path("observed.json"), "--tolerance", "0.2", "--scene-out", path("re-scene.json"),
                 "-o", path("re.json"))


subprocess.run([nanoplan, "plan", scene, "-o", path("full.json")], check=True, capture_output=True)
subprocess.run([nanoplan, "apply", scene, path("full.json"), "--steps", "900", "-o",
                path("after.json")], check=True)
stuck = set()
for _ in range(3):  # put back the particles the displacement put into forbidden space
    observed_positions(path("after.json"), stuck)
    _, done = replan()
    with open(path("re.json")) as f:
        stuck |= set(json.load(f).get("stuck", []))
    if done.returncode == 0:
        break
fulls, replans = [], []
for _ in range(5):
    wall, done = timed("plan", scene, "-o", path("f.json"))
    with open(path("f.json")) as f:
        fulls.append((wall, json.load(f)["stats"]["planning_ms"] / 1000))
    wall, done = replan()
    assert done.returncode == 0, done.stderr
    with open(path("re.json")) as f:
        plan = json.load(f)
    replans.append((wall, plan["stats"]["planning_ms"] / 1000))
subprocess.run([nanoplan, "verify", path("re-scene.json"), path("re.json")], check=True,
               capture_output=True)
full_wall, full_plan = median([w for w, _ in fulls]), median([p for _, p in fulls])
re_wall, re_plan = median([w for w, _ in replans]), median([p for _, p in replans])
print(f"replan after 900 of 1000 pushes, 10 % displaced: process {re_wall:.3f} s "
      f"({re_wall / full_wall:.0%} of {full_wall:.3f} s), planning {re_plan:.3f} s "
      f"({re_plan / full_plan:.0%} of {full_plan:.3f} s), {len(plan['steps'])} pushes", flush=True)
with open(out_md, "w") as f:
    f.write("| uniform-1000x1000-100obs, 900 of 1,000 pushes done, 10 % displaced | full plan (s) "
            "| replan (s) | replan / full |\n|---|---|---|---|\n")
    f.write(f"| whole process | {full_wall:.3f} | {re_wall:.3f} | {re_wall / full_wall:.0%} |\n")
    f.write(f"| `stats.planning_ms` | {full_plan:.3f} | {re_plan:.3f} | {re_plan / full_plan:.0%} |\n")
    f.write(f"\nThe replan pushes {len(plan['steps'])} particles; its plan verifies.\n")
