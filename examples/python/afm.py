"""From image analysis to tip moves: particle centres as Gwyddion exports them (CSV, pixel
coordinates with y down), an electrode as an obstacle, a 5 x 5 target lattice; plan, verify,
picture.

Run from a build tree: PYTHONPATH=build/python /usr/bin/python3 examples/python/afm.py
"""
import os
import pathlib

import numpy as np

import nanoplan

out = pathlib.Path(os.environ.get("NANOPLAN_EXAMPLE_OUT",
                                  pathlib.Path(__file__).resolve().parents[1] / "out"))
out.mkdir(parents=True, exist_ok=True)

# 80 gold particles found in a 1024 x 1024 px image of a 2 um field (1 px = 1.953125 nm).
rng = np.random.default_rng(3)
px = rng.uniform(40, 984, size=(400, 2))
px = px[(px[:, 0] < 230) | (px[:, 0] > 330) | (px[:, 1] < 280) | (px[:, 1] > 780)]
keep = [px[0]]
for p in px[1:]:  # image analysis reports separated particles
    if len(keep) < 80 and min(np.hypot(*(np.array(keep) - p).T)) > 40:
        keep.append(p)
px = np.array(keep)
# An electrode, traced in the same image (pixels, y down), to keep 10 nm (5.12 px) away from.
electrode = [(250, 300), (310, 300), (310, 760), (250, 760)]
# The target: a 5 x 5 lattice of 60 nm pitch, in the image's frame too.
lattice = [(700 + 30.72 * i, 420 + 30.72 * j) for i in range(5) for j in range(5)]

with open(out / "particles.csv", "w") as f:
    f.write("Id,X [px],Y [px]\n")
    for k, (x, y) in enumerate(px):
        f.write(f"p{k},{x:.2f},{y:.2f}\n")
with open(out / "lattice.csv", "w") as f:
    f.write("x,y\n" + "".join(f"{x:.2f},{y:.2f}\n" for x, y in lattice))
with open(out / "electrode.csv", "w") as f:
    f.write("obstacle,x,y,clearance\n" + "".join(f"e,{x},{y},5.12\n" for x, y in electrode))

# Every table through one transform: y = 1024 - y, then 1.953125 nm per pixel.
scene = nanoplan.scene_from_tables(out / "particles.csv", out / "lattice.csv",
                                   out / "electrode.csv", id_column="Id", scale=1.953125,
                                   image_height=1024, radius=7.5)
plan = nanoplan.plan(scene)
valid, violations = nanoplan.verify(scene, plan)
print(f"{len(px)} particles -> {len(lattice)} sites: {plan.status}, {len(plan.steps)} pushes, "
      f"push {plan.cost['push']:.0f} nm, travel {plan.cost['travel']:.0f} nm; "
      f"verifier: {'valid' if valid else violations}")
(out / "afm.svg").write_text(nanoplan.render(scene, plan))
plan.save(str(out / "afm.plan.json"))
