"""Defect-free atom array: a 30 x 30 tweezer grid (4 um spacing) loaded with probability 0.5,
rearranged into the centred 20 x 20 block with nanoplan's defaults.

Run from a build tree: PYTHONPATH=build/python /usr/bin/python3 examples/python/atoms.py
"""
import os
import pathlib

import numpy as np

import nanoplan

GRID, BLOCK, SPACING, LOAD = 30, 20, 4.0, 0.5

rng = np.random.default_rng(1)
ij = np.argwhere(rng.random((GRID, GRID)) < LOAD)  # loaded traps
atoms = ij * SPACING
lo = (GRID - BLOCK) // 2
bi, bj = np.meshgrid(np.arange(lo, lo + BLOCK), np.arange(lo, lo + BLOCK), indexing="ij")
sites = np.column_stack([bi.ravel(), bj.ravel()]) * SPACING

# Atoms touch at one spacing: the interference distance is the spacing. Priorities fall ring by
# ring from the block's centre: were the atoms too few, the holes would go to the rim.
ring = np.maximum(np.abs(2 * (bi - lo) - (BLOCK - 1)), np.abs(2 * (bj - lo) - (BLOCK - 1))) // 2
scene = nanoplan.scene(atoms, sites, radius=SPACING / 4, interference=SPACING, units="um",
                       priorities=((BLOCK - 1) // 2 - ring).ravel())
plan = nanoplan.plan(scene)
valid, violations = nanoplan.verify(scene, plan)
stats = plan.stats
print(f"{len(atoms)} atoms, {len(sites)} sites: plan {plan.status}, {len(plan.steps)} moves, "
      f"{stats['moved_in_place']} of them atoms already on a site, "
      f"{stats['planning_ms']:.0f} ms; verifier: {'valid' if valid else violations}")

# The moves as arrays, e.g. for the tweezer controller: start, end and path length per move.
starts = np.array([s.path[0] for s in plan.steps])
ends = np.array([s.path[-1] for s in plan.steps])
print(f"mean move {np.hypot(*(ends - starts).T).mean():.2f} um, "
      f"tip travel {plan.cost['travel']:.0f} um")

out = pathlib.Path(os.environ.get("NANOPLAN_EXAMPLE_OUT",
                                  pathlib.Path(__file__).resolve().parents[1] / "out"))
out.mkdir(parents=True, exist_ok=True)
(out / "atoms.svg").write_text(nanoplan.render(scene, plan))
plan.save(str(out / "atoms.plan.json"))
