#!/usr/bin/python3
"""The viewer in a real browser: Debian's chromium, headless, opens the page `nanoplan view`
wrote at #step=K for several K and the positions the page reports (<pre id="state">, with
&dump=1) must equal the scene `nanoplan apply` replays to step K, exactly; a screenshot must not
be blank; the canvas it dumps must show every object at its replayed position, and must not
change when the trails are stroked directly instead of from the page's cached images of them. Exits 77 (ctest's skip)
with a loud message when chromium is not installed.

    viewer_test.py NANOPLAN_BINARY SCRATCH_DIR
"""
import base64
import html
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import zlib


def run(args, ok=(0, 2)):
    """Runs a command; its exit status must be one of `ok` (plan: 0 ok, 2 infeasible)."""
    r = subprocess.run(args, capture_output=True, text=True, timeout=300)
    if r.returncode not in ok:
        raise SystemExit(f"FAIL: {' '.join(args)} exited {r.returncode}: {r.stderr.strip()}")
    return r


def chromium(*args):
    """Chromium headless, sandbox off (CI runs as root), no GPU, its chatter dropped."""
    cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
           "--window-size=1000,700", "--virtual-time-budget=5000", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


def page_state(page, query):
    dom = chromium("--dump-dom", f"file://{page}#{query}").stdout
    body = re.search(r"<body([^>]*)>", dom)
    assert body, f"no <body> in the dumped page for #{query}"
    attrs = dict(re.findall(r'data-([a-z-]+)="([^"]*)"', body.group(1)))
    pre = re.search(r'<pre id="state"[^>]*>(.*?)</pre>', dom, re.S)
    state = json.loads(html.unescape(pre.group(1))) if pre and pre.group(1) else None
    png = re.search(r'<pre id="pixels"[^>]*>data:image/png;base64,([^<]*)</pre>', dom)
    if state is not None and png:  # the canvas as the page drew it, in rows of (r, g, b)
        state["pixels"] = png_pixels(base64.b64decode(png.group(1)))
    return attrs, state


def png_pixels(source):
    """Decodes an 8-bit RGB or RGBA, non-interlaced PNG (what chromium writes), a file or its
    bytes, into rows."""
    data = source if isinstance(source, bytes) else open(source, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        chunk = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", chunk)
            assert depth == 8 and colour in (2, 6) and interlace == 0, "unexpected PNG format"
            bpp = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += chunk
        pos += 12 + n
    raw, stride, rows, prev = zlib.decompress(idat), width * bpp, [], bytearray(width * bpp)
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * bpp:x * bpp + 3]) for x in range(width)])
        prev = line
    return rows


def check_scene(scene, name, discs_as_paths=False):
    plan, page = f"{SCRATCH}/{name}.plan.json", f"{SCRATCH}/{name}.html"
    run([NANOPLAN, "plan", scene, "-o", plan])
    run([NANOPLAN, "verify", scene, plan], ok=(0,))
    run([NANOPLAN, "view", scene, plan, "-o", page], ok=(0,))
    steps = len(json.load(open(plan))["steps"])
    assert steps >= 3, f"{name}: want a plan of several steps, got {steps}"
    opened = sorted({0, 1, steps // 2, steps - 1, steps})
    for k in opened:
        attrs, state = page_state(page, f"step={k}&dump=1")
        assert attrs.get("step") == str(k), f"{name}: opened #step={k}, page says {attrs}"
        after = f"{SCRATCH}/{name}.after{k}.json"
        run([NANOPLAN, "apply", scene, plan, "--steps", str(k), "-o", after], ok=(0,))
        want = [o["at"] for o in json.load(open(after))["objects"]]
        assert state and state["step"] == k, f"{name}: no state dumped at step {k}"
        assert state["positions"] == want, f"{name}: positions at step {k} differ from apply's"
        assert float(attrs.get("draw-ms", "nan")) >= 0, f"{name}: no draw time reported"
    # 200 jumps back and forth (the page's own bench), then the state where they ended.
    attrs, state = page_state(page, "step=0&dump=1&bench=1")
    k = int(attrs["step"])
    after = f"{SCRATCH}/{name}.after-jumps.json"
    run([NANOPLAN, "apply", scene, plan, "--steps", str(k), "-o", after], ok=(0,))
    assert state["positions"] == [o["at"] for o in json.load(open(after))["objects"]], (
        f"{name}: positions after 200 jumps, ending at step {k}, differ from apply's")
    # Out-of-range steps are clamped, not errors.
    assert page_state(page, f"step={steps + 7}")[0].get("step") == str(steps)
    assert page_state(page, "step=-3")[0].get("step") == "0"
    # A screenshot that shows a scene: many colours, a good share of pixels not background.
    shot = f"{SCRATCH}/{name}.png"
    chromium(f"--screenshot={shot}", f"file://{page}#step={steps // 2}")
    rows = png_pixels(shot)
    pixels = [p for row in rows for p in row]
    drawn = sum(1 for p in pixels if p != (255, 255, 255))
    assert len(set(pixels)) > 50, f"{name}: the screenshot has {len(set(pixels))} colours"
    assert drawn > len(pixels) // 50, f"{name}: the screenshot is almost blank ({drawn} drawn)"
    check_objects_drawn(scene, plan, page, name, steps // 2, discs_as_paths)
    check_trail_marks(page, name, steps)
    print(f"{name}: {steps} steps, the states at steps {opened} and after 200 jumps equal "
          f"apply's; screenshot "
          f"{len(rows[0])}x{len(rows)}, {len(set(pixels))} colours")


def check_objects_drawn(scene, plan, page, name, k, discs_as_paths):
    """Every object that is neither stuck nor the one just pushed is drawn in its own colour
    (a dark slate, mixed with whatever lies under it) at the canvas pixel where the page's view
    puts the position `apply` replays: a disc drawn in the wrong place or size fails here."""
    attrs, state = page_state(page, f"step={k}&dump=1")
    rows, v = state["pixels"], state["view"]
    # Small discs come from the page's pixel buffer, wide ones are drawn as paths.
    assert (int(attrs["path-discs"]) > 0) == discs_as_paths, f"{name}: {attrs['path-discs']}"
    after = f"{SCRATCH}/{name}.objects{k}.json"
    run([NANOPLAN, "apply", scene, plan, "--steps", str(k), "-o", after], ok=(0,))
    steps = json.load(open(plan))["steps"]
    pushed = steps[k - 1]["object"] if k > 0 else None
    stuck = set(json.load(open(plan)).get("stuck", []))
    checked = 0
    for o in json.load(open(after))["objects"]:
        if o["id"] == pushed or o["id"] in stuck:
            continue
        x = v["dpr"] * (v["width"] / 2 + (o["at"][0] - v["cx"]) * v["scale"])
        y = v["dpr"] * (v["height"] / 2 - (o["at"][1] - v["cy"]) * v["scale"])
        p = rows[int(y)][int(x)]
        assert max(p) <= 160 and p[2] >= p[0], (
            f"{name}: object {o['id']} at step {k} should be drawn at canvas pixel "
            f"({int(x)}, {int(y)}), which is {p}")
        checked += 1
    assert checked >= 2, f"{name}: only {checked} objects checked"


def check_trail_marks(page, name, steps):
    """With trail blocks of an eighth of the plan the last step starts from a cached image of
    the earlier trails; stroking every trail directly instead (#marks=0) must give the same
    pixels."""
    query = f"step={steps - 1}&block={max(1, steps // 8)}&dump=1"
    cached, a = page_state(page, query)
    direct, b = page_state(page, query + "&marks=0")
    assert int(cached.get("trail-mark", "0")) > 0, f"{name}: no cached trails were used"
    assert direct.get("trail-mark") == "0", f"{name}: #marks=0 still used cached trails"
    differ = sum(1 for ra, rb in zip(a["pixels"], b["pixels"]) for pa, pb in zip(ra, rb)
                 if max(abs(u - w) for u, w in zip(pa, pb)) > 2)
    assert differ == 0, f"{name}: {differ} pixels differ between cached and direct trails"


if __name__ == "__main__":
    NANOPLAN, SCRATCH = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
    if not CHROMIUM:
        print("*" * 72 + "\nSKIPPED: chromium is not installed, so the viewer was NOT tested in "
              "a browser.\nInstall it with tools/setup (Debian package chromium).\n" + "*" * 72)
        sys.exit(77)
    os.makedirs(SCRATCH, exist_ok=True)
    data = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data")
    check_scene(os.path.join(data, "three-cycle.json"), "three-cycle")
    generated = f"{SCRATCH}/cups.json"
    run([NANOPLAN, "generate", "--layout", "cups", "--objects", "40", "--seed", "7", "-o",
         generated], ok=(0,))
    check_scene(generated, "cups")
    # Three objects that fill the window: discs far wider than the buffer's sprites, drawn as
    # paths instead.
    big = f"{SCRATCH}/big-discs.json"
    json.dump({"format": "nanoplan-scene/1", "units": "nm", "object_radius": 2.0,
               "objects": [{"id": f"o{i}", "at": [10 * i, 0]} for i in range(3)],
               "destinations": [{"id": f"d{i}", "at": [10 * i, 9]} for i in range(3)],
               "obstacles": []}, open(big, "w"))
    check_scene(big, "big-discs", discs_as_paths=True)
