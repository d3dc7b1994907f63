"""The Python extension against its oracles: the command line's plans, scipy's assignment,
brute-force geometry, the verifier on every plan, and the contract's error messages."""

import json
import os
import pathlib
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import nanoplan

HERE = pathlib.Path(__file__).resolve().parent
DATA = HERE.parent / "data"
ROOT = HERE.parent.parent
BINARY = os.environ.get("NANOPLAN_BINARY")


def without_stats(text):
    plan = json.loads(text)
    plan.pop("stats", None)
    return plan


def test_a_scene_from_arrays_plans_and_verifies():
    objects = np.array([[0.0, 0.0], [10.0, 0.0], [20.0, 0.0]])
    destinations = np.array([[0.0, 30.0], [10.0, 30.0], [20.0, 30.0]])
    wall = np.array([[-5.0, 14.0], [25.0, 14.0], [25.0, 16.0], [-5.0, 16.0]])
    s = nanoplan.scene(objects, destinations, radius=1.0, obstacles=[wall], clearances=[2.0],
                       object_ids=["a", "b", "c"], workspace=(-40, -10, 60, 40))
    p = nanoplan.plan(s)
    assert p.status == "ok"
    assert len(p.steps) == 3
    valid, violations = nanoplan.verify(s, p)
    assert valid, violations
    starts = {st.object: st.path[0] for st in p.steps}
    for i, oid in enumerate(["a", "b", "c"]):
        np.testing.assert_array_equal(starts[oid], objects[i])
    for st in p.steps:
        assert st.path.shape[1] == 2 and st.kind == "detour"
        ok = nanoplan.CSpace([wall], [2.0], workspace=(-40, -10, 60, 40)).segments_are_safe(
            st.path[:-1], st.path[1:])
        assert ok.all()
    arrays = s.arrays()
    np.testing.assert_array_equal(arrays["objects"], objects)
    assert arrays["object_ids"] == ["a", "b", "c"]


SCENES = sorted(p.relative_to(DATA) for p in list(DATA.glob("*.json")) +
                list((DATA / "reference").glob("*.json")))


@pytest.mark.skipif(not BINARY, reason="NANOPLAN_BINARY names the command line to compare with")
@pytest.mark.parametrize("name", [str(p) for p in SCENES])
def test_plans_are_the_command_lines(name, tmp_path):
    path = DATA / name
    mine = nanoplan.plan(nanoplan.load_scene(str(path)))
    out = tmp_path / "plan.json"
    subprocess.run([BINARY, "plan", str(path), "-o", str(out)], check=False)
    assert without_stats(mine.to_json()) == without_stats(out.read_text())
    valid, violations = nanoplan.verify(nanoplan.load_scene(str(path)), mine)
    assert valid, violations


def test_options_are_the_contracts_and_bad_ones_raise_value_error():
    s = nanoplan.generate("uniform", objects=20, seed=3)
    a = nanoplan.plan(s, cost="squared", order="nearest_next", resolve_cycles=False)
    b = nanoplan.scene_from_json(s.to_json())
    assert without_stats(a.to_json()) == without_stats(
        nanoplan.plan(b, cost="squared", order="nearest_next", resolve_cycles=False).to_json())
    assert "fallback" in nanoplan.option_names()
    with pytest.raises(ValueError, match='unknown option "speed"'):
        nanoplan.plan(s, speed=3)
    with pytest.raises(ValueError, match='cost must be "length", "squared" or "turns"'):
        nanoplan.plan(s, cost="cheap")


def test_bad_scenes_raise_value_error_naming_the_field():
    with pytest.raises(ValueError, match=r"objects\[1\]: coordinates must be finite"):
        nanoplan.scene([[0, 0], [np.nan, 1]], [[5, 5], [6, 6]])
    with pytest.raises(ValueError, match=r"<arrays>: object_radius"):
        nanoplan.scene([[0, 0]], [[5, 5]], radius=-1)
    with pytest.raises(ValueError, match=r"objects must be an \(n, 2\) array"):
        nanoplan.scene([1, 2, 3], [[5, 5]])
    with pytest.raises(ValueError, match=r"<json>"):
        nanoplan.scene_from_json('{"objects": [}')


def test_an_infeasible_plan_is_a_result_with_reasons():
    s = nanoplan.scene([[0, 0]], [[5, 0], [10, 0]], radius=1)
    p = nanoplan.plan(s)
    assert p.status == "infeasible"
    assert list(p.reasons.values()) == ["too_few"]
    assert len(p.unreachable) == 1 and p.message
    assert nanoplan.verify(s, p)[0]


def test_priorities_choose_which_destination_one_object_fills():
    # One object between two destinations, the nearer one at the lower level: the higher wins.
    s = nanoplan.scene([[0, 0]], [[3, 0], [-9, 0]], radius=1, priorities=[0, 2])
    p = nanoplan.plan(s)
    assert p.status == "infeasible" and p.unreachable == ["d0"]
    assert nanoplan.verify(s, p)[0]
    flat = nanoplan.plan(nanoplan.scene([[0, 0]], [[3, 0], [-9, 0]], radius=1))
    assert flat.unreachable == ["d1"]  # without levels, the nearer one
    with pytest.raises(ValueError, match="priorities differ in number"):
        nanoplan.scene([[0, 0]], [[3, 0]], priorities=[1, 2])


def test_a_tweezer_array_is_planned_along_its_grid_unless_asked_not_to():
    # 12 x 12 traps, spacing 4, the centred 8 x 8 block; interference half the spacing: each
    # empty site takes one atom between the rows, and no atom already on a site moves.
    rng = np.random.default_rng(3)
    traps = np.array([[4.0 * i, 4.0 * j] for j in range(12) for i in range(12)])
    atoms = traps[rng.random(len(traps)) < 0.7]
    sites = np.array([[4.0 * i, 4.0 * j] for j in range(2, 10) for i in range(2, 10)])
    s = nanoplan.scene(atoms, sites, radius=1.0, interference=2.0)
    p = nanoplan.plan(s)
    assert p.status == "ok" and nanoplan.verify(s, p)[0]
    on_site = {tuple(a) for a in sites} & {tuple(a) for a in atoms}
    assert p.stats["lattice_pushes"] == len(p.steps) == len(sites) - len(on_site)
    assert p.stats["moved_in_place"] == 0
    general = nanoplan.plan(s, lattice=False)
    assert general.status == "ok" and nanoplan.verify(s, general)[0]
    assert general.stats["lattice_pushes"] == 0


def test_progress_lines_arrive_and_a_raising_callback_propagates():
    s = nanoplan.generate("uniform", objects=30, seed=2)
    lines = []
    nanoplan.plan(s, progress=lines.append)
    assert any(line.startswith("c-space: started") for line in lines)
    assert any(line.startswith("report: done") for line in lines)

    def stop(line):
        raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        nanoplan.plan(s, progress=stop)


def test_the_gil_is_released_while_planning():
    s = nanoplan.generate("uniform", objects=600, obstacles=40, seed=5)
    done = threading.Event()
    result = {}

    def work():
        result["plan"] = nanoplan.plan(s)
        done.set()

    t = threading.Thread(target=work)
    spins = 0
    t.start()
    time.sleep(0.01)
    while not done.is_set():
        spins += 1  # runs only while the planner does not hold the GIL
    t.join()
    assert result["plan"].status in ("ok", "infeasible")
    assert result["plan"].stats["planning_ms"] > 20  # long enough for the count to mean much
    assert spins > 1000


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_linear_sum_assignment_matches_scipy(seed):
    scipy_optimize = pytest.importorskip("scipy.optimize")
    rng = np.random.default_rng(seed)
    for shape in [(1, 1), (5, 5), (7, 12), (12, 7), (40, 40), (30, 55)]:
        cost = rng.random(shape) * 100
        forbidden = rng.random(shape) < 0.2
        for maximize in (False, True):
            # Forbidden is +inf when minimising and -inf when maximising, as scipy reads them.
            matrix = np.where(forbidden, -np.inf if maximize else np.inf,
                              -cost if maximize else cost)
            try:
                r0, c0 = scipy_optimize.linear_sum_assignment(matrix, maximize=maximize)
            except ValueError as e:
                with pytest.raises(ValueError, match=str(e)):
                    nanoplan.linear_sum_assignment(matrix, maximize=maximize)
                continue
            r1, c1 = nanoplan.linear_sum_assignment(matrix, maximize=maximize)
            assert len(r1) == len(r0) == min(shape)
            assert list(r1) == sorted(r1)
            assert len(set(c1)) == len(c1)
            total0, total1 = matrix[r0, c0].sum(), matrix[r1, c1].sum()
            assert np.isfinite(total1)
            assert total1 == pytest.approx(total0, rel=1e-12, abs=1e-9), (shape, maximize)


def test_linear_sum_assignment_refuses_what_scipy_refuses():
    with pytest.raises(ValueError, match="invalid numeric entries"):
        nanoplan.linear_sum_assignment(np.array([[1.0, np.nan]]))
    with pytest.raises(ValueError, match="infeasible"):
        nanoplan.linear_sum_assignment(np.array([[np.inf, np.inf], [1.0, 2.0]]))
    with pytest.raises(ValueError):
        nanoplan.linear_sum_assignment(np.array([1.0, 2.0]))
    r, c = nanoplan.linear_sum_assignment(np.zeros((0, 3)))
    assert len(r) == 0 and len(c) == 0


def test_cspace_points_agree_with_the_distance_to_a_point_obstacle():
    # One point obstacle of clearance 1: a point is forbidden iff it is closer than 1, up to
    # the outward rounding of the arc (22.5 degree segments reach at most 1 / cos(11.25°)).
    cs = nanoplan.CSpace([np.array([[0.0, 0.0]])], [1.0])
    rng = np.random.default_rng(7)
    p = rng.uniform(-2, 2, size=(4000, 2))
    d = np.hypot(p[:, 0], p[:, 1])
    free = cs.points_are_free(p)
    assert not free[d < 1].any()
    assert free[d > 1 / np.cos(np.radians(11.25)) + 1e-12].all()
    # Segments: vectorised equals one by one, and a segment is unsafe if a point on it is.
    q = rng.uniform(-2, 2, size=(500, 2))
    many = cs.segments_are_safe(p[:500], q)
    one = np.array([cs.segments_are_safe(p[k:k + 1], q[k:k + 1])[0] for k in range(500)])
    np.testing.assert_array_equal(many, one)
    t = np.linspace(0, 1, 200)
    for k in range(500):
        pts = p[k] + np.outer(t, q[k] - p[k])
        if many[k]:
            assert (np.hypot(pts[:, 0], pts[:, 1]) >= 1 - 1e-12).all()


def test_shortest_paths_are_safe_and_no_longer_than_a_known_detour():
    square = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
    cs = nanoplan.CSpace([square], [0.5], max_arc_angle_deg=5)
    path = cs.shortest_path([-3, 0], [3, 0])
    assert path is not None
    np.testing.assert_array_equal(path[0], [-3, 0])
    np.testing.assert_array_equal(path[-1], [3, 0])
    assert cs.segments_are_safe(path[:-1], path[1:]).all()
    length = np.hypot(*np.diff(path, axis=0).T).sum()
    # Above the square along its offset: at least the straight 6, at most the detour over
    # its top corners at height 1.5 + the arc allowance.
    assert 6 < length < 2 * np.hypot(2, 1.5) + 2 + 0.1
    many = cs.shortest_paths([-3, 0], np.array([[3.0, 0.0], [0.0, 0.0], [0.0, 3.0]]))
    assert many[1] is None  # inside the obstacle
    np.testing.assert_allclose(many[0], path)
    assert len(many[2]) >= 2
    assert len(cs.regions()) == 1 and cs.regions()[0]["outer"].shape[1] == 2


def test_path_lengths_are_the_shortest_paths_lengths_from_every_source():
    rng = np.random.default_rng(12)
    squares = [c + np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
               for c in ([0.0, 0.0], [4.0, 1.0], [-3.0, 3.0])]
    cs = nanoplan.CSpace(squares, [0.5, 0.3, 0.4], max_arc_angle_deg=10)
    sources = rng.uniform(-6, 7, size=(12, 2))
    targets = np.vstack([rng.uniform(-6, 7, size=(40, 2)), [[0.0, 0.0]]])  # the last inside
    lengths = cs.path_lengths(sources, targets)
    assert lengths.shape == (12, 41)
    straight = np.hypot(*(sources[:, None, :] - targets[None, :, :]).transpose(2, 0, 1))
    for i, s in enumerate(sources):
        for k, path in enumerate(cs.shortest_paths(s, targets)):
            if path is None:
                assert lengths[i, k] == np.inf
                continue
            along = np.hypot(*np.diff(path, axis=0).T).sum()
            np.testing.assert_allclose(lengths[i, k], along, rtol=1e-12)
            assert lengths[i, k] >= straight[i, k] * (1 - 1e-12)
    assert np.isinf(lengths[:, -1]).all()  # a target inside an obstacle: no path
    free = cs.points_are_free(sources)
    safe = cs.segments_are_safe(np.repeat(sources, 40, axis=0), np.tile(targets[:40], (12, 1)))
    both = (safe.reshape(12, 40) & free[:, None] & cs.points_are_free(targets[:40])[None, :])
    assert both.any() and (~both).any()  # straight pairs and detours both
    np.testing.assert_allclose(lengths[:, :40][both], straight[:, :40][both], rtol=1e-12)
    assert (lengths[:, :40][~both & np.isfinite(lengths[:, :40])] >
            straight[:, :40][~both & np.isfinite(lengths[:, :40])]).all()
    assert cs.path_lengths(np.zeros((0, 2)), targets).shape == (0, 41)
    with pytest.raises(ValueError):
        cs.path_lengths(sources, np.array([[np.nan, 0.0]]))


def test_disturbs_is_the_contracts_rule_three():
    path = np.array([[0.0, 0.0], [10.0, 0.0]])
    assert nanoplan.disturbs([5, 0.9], path, 1.0)
    assert not nanoplan.disturbs([5, 1.0], path, 1.0)  # exactly at the distance: not closer
    assert not nanoplan.disturbs([-0.5, 0], path, 1.0)  # touching the start, pushed away
    with pytest.raises(ValueError):
        nanoplan.disturbs([0, 0], np.zeros((0, 2)), 1.0)


def test_tables_render_and_files(tmp_path):
    (tmp_path / "o.csv").write_text("X [nm],Y [nm]\n0,0\n10,0\n")
    (tmp_path / "d.csv").write_text("x,y\n0,20\n10,20\n")
    s = nanoplan.scene_from_tables(tmp_path / "o.csv", tmp_path / "d.csv", radius=2)
    p = nanoplan.plan(s)
    assert p.status == "ok"
    p.save(str(tmp_path / "p.json"))
    s.save(str(tmp_path / "s.json"))
    again = nanoplan.load_plan(str(tmp_path / "p.json"))
    assert nanoplan.verify(nanoplan.load_scene(str(tmp_path / "s.json")), again)[0]
    svg = nanoplan.render(s, p)
    assert svg.startswith("<svg") or svg.startswith("<?xml")
    other = nanoplan.scene([[1, 1], [11, 1]], [[0, 20], [10, 20]], radius=2)
    with pytest.raises(ValueError, match="a plan of another scene"):
        nanoplan.render(other, p)
    with pytest.raises(ValueError):
        nanoplan.scene_from_tables(tmp_path / "missing.csv", tmp_path / "d.csv")


def test_pictures_frame_mark_and_play(tmp_path):
    s = nanoplan.generate("uniform", objects=12, obstacles=3, seed=2)
    p = nanoplan.plan(s)
    # A viewport of a hair's width still frames: corners are passed as doubles, not as text.
    svg = nanoplan.render(s, p, viewport=(0, 0, 1e-9, 1e-9))
    assert 'class="tick-x"' in svg
    assert 'class="tick-x"' in nanoplan.render(s, p, zoom="destinations")
    with pytest.raises(ValueError, match="x0 < x1"):
        nanoplan.render(s, p, viewport=(1, 0, 0, 1))
    with pytest.raises(ValueError, match="all or destinations"):
        nanoplan.render(s, p, zoom="pattern")
    page = nanoplan.view(s, p)
    assert page.startswith("<!doctype html>") and "<canvas" in page
    assert page.count("</script>") == 2
    # A plan that breaks the contract is drawn with its violations marked.
    bad = json.loads(p.to_json())
    bad["cost"]["total"] = 1e-3
    bad = nanoplan.plan_from_json(json.dumps(bad))
    assert "violations marked" in nanoplan.render(s, bad)
    assert "cost.total is" in nanoplan.view(s, bad)


def test_generate_is_the_command_lines_and_refuses_unknown_options():
    a = nanoplan.generate("array", grid=10, load=0.6, seed=4)
    b = nanoplan.generate("array", grid=10, load=0.6, seed=4)
    assert a.to_json() == b.to_json()
    if BINARY:
        out = subprocess.run([BINARY, "generate", "--layout", "array", "--grid", "10", "--load",
                              "0.6", "--seed", "4"], capture_output=True, text=True, check=True)
        assert json.loads(out.stdout) == json.loads(a.to_json())
    with pytest.raises(ValueError, match="unknown option"):
        nanoplan.generate("array", grids=3)


@pytest.mark.parametrize("example", ["atoms.py", "afm.py"])
def test_examples_run(example, tmp_path):
    env = dict(os.environ, NANOPLAN_EXAMPLE_OUT=str(tmp_path))
    out = subprocess.run([sys.executable, str(ROOT / "examples" / "python" / example)],
                         capture_output=True, text=True, env=env, timeout=300)
    assert out.returncode == 0, out.stderr
    assert "valid" in out.stdout


def test_ctrl_c_interrupts_planning():
    # A plan of about two minutes here (10,000 objects, 1,000 obstacles), interrupted two
    # seconds in: the process must stop long before the plan would end.
    script = (
        "import nanoplan\n"
        "s = nanoplan.generate('uniform', objects=10000, obstacles=1000, seed=1)\n"
        "print('started', flush=True)\n"
        "nanoplan.plan(s)\n"
        "print('finished', flush=True)\n")
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=dict(os.environ))
    assert proc.stdout.readline().strip() == "started"
    time.sleep(2.0)
    sent = time.monotonic()
    proc.send_signal(2)  # SIGINT, as Ctrl-C sends it
    out, err = proc.communicate(timeout=300)
    assert "finished" not in out
    assert proc.returncode != 0
    assert "KeyboardInterrupt" in err
    assert time.monotonic() - sent < 30


def test_moves_follow_the_time_model_and_scene_after_moves_the_objects():
    s = nanoplan.scene([[0, 0], [30, 0]], [[0, 20], [30, 40]], radius=1,
                       robot={"push_speed": 10, "travel_speed": 100, "land_s": 1, "lift_s": 0.5},
                       robot_start=(0, -10))
    p = nanoplan.plan(s)
    moves, total, problems = nanoplan.moves(s, p)
    assert problems == []
    assert total == pytest.approx(sum(m["seconds"] for m in moves))
    assert total == pytest.approx(p.stats["execution_s"])
    for a, b in zip(moves, moves[1:]):
        assert a["to"] == pytest.approx(b["from"])
    assert [m["kind"] for m in moves].count("land") == 2
    after = nanoplan.scene_after(s, p, 1).arrays()
    moved = p.steps[0]
    k = after["object_ids"].index(moved.object)
    np.testing.assert_array_equal(after["objects"][k], moved.path[-1])
    with pytest.raises(ValueError):
        nanoplan.moves(nanoplan.scene([[0, 0]], [[5, 5]]), nanoplan.plan(nanoplan.scene([[0, 0]], [[5, 5]])))
