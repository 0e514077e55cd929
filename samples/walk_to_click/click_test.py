#!/usr/bin/env python3
"""End-to-end test of walk_to_click through the window system.

Starts a private Xvfb (Mesa software GL), runs the sample with --state-out,
clicks on the ground with xdotool (real X input events: pointer motion,
button presses, the shift key, L held to face the mouse), and checks from
the state file that the character walked to every clicked target and stood
still there, and that its chest faced the mouse while L was held. Saves a
screenshot of the last frame.

The screen position of a world point comes from the camera the sample
writes into its state file (view-projection matrix and window size), so
the clicks land where intended whatever the default camera is.

Exit codes: 0 pass, 1 fail, 77 skipped (no Xvfb or xdotool, or no X
server could be started; under CI=true that is a failure instead).
"""

import argparse
import json
import math
import os
import shutil
import signal
import struct
import subprocess
import sys
import time
import zlib

SKIP = 77
# Plain clicks, each walked to the end before the next; then one
# shift-click path (a target and two appended waypoints).
CLICKS = [(1.0, -3.0), (-2.0, -1.5), (0.0, 1.0)]
SHIFT_PATH = [(1.0, 0.5), (-1.0, -2.5), (-2.5, 0.5)]
# Then a walk along -z from the last target holding L with the mouse on a
# point ahead and to the side (the chest turns 25-50 degrees off the way of
# travel), looked at between FACE_WINDOW_Z (after the walk's first turn,
# before it slows down to stop).
FACE_WALK = ((-2.5, -3.0), (-0.5, -3.5))
FACE_WINDOW_Z = (-1.0, -2.3)
FACE_TOL_DEG = 15.0
REACH_M = 0.3        # the character must come this close to each target
CLICK_TOL_M = 0.08   # the sample must put the target this close to the aimed point


def in_ci():
    return os.environ.get("CI", "").lower() in ("1", "true", "yes")


def skip_or_fail(message):
    if in_ci():
        print(f"FAIL (CI=true, so this cannot be skipped): {message}")
        sys.exit(1)
    print(f"SKIP: {message}")
    sys.exit(SKIP)


def fail(message):
    print(f"FAIL: {message}")
    sys.exit(1)


def start_xvfb(log_path):
    """A private X server; -displayfd lets it pick a free display number."""
    read_fd, write_fd = os.pipe()
    log = open(log_path, "w")
    try:
        proc = subprocess.Popen(
            ["Xvfb", "-displayfd", str(write_fd), "-screen", "0", "1280x720x24",
             "-nolisten", "tcp", "-noreset"],
            pass_fds=(write_fd,), stdout=log, stderr=subprocess.STDOUT)
    except OSError as e:
        skip_or_fail(f"cannot run Xvfb: {e}")
    os.close(write_fd)
    number = b""
    deadline = time.time() + 15
    os.set_blocking(read_fd, False)
    while time.time() < deadline and proc.poll() is None:
        try:
            chunk = os.read(read_fd, 64)
        except BlockingIOError:
            chunk = None
        if chunk:
            number += chunk
            if number.endswith(b"\n"):
                break
        time.sleep(0.05)
    os.close(read_fd)
    if not number.strip().isdigit():
        proc.kill()
        skip_or_fail(f"Xvfb did not start (see {log_path})")
    return proc, ":" + number.decode().strip()


def read_state(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def wait_state(path, what, predicate, timeout, sample):
    deadline = time.time() + timeout
    state = None
    while time.time() < deadline:
        if sample.poll() is not None:
            fail(f"the sample exited ({sample.returncode}) while waiting for {what}")
        state = read_state(path)
        if state is not None and predicate(state):
            return state
        time.sleep(0.2)
    fail(f"timed out after {timeout:.0f} s waiting for {what}; last state: "
         f"{json.dumps(state.get('character') if state else None)[:600]}")


def project(state, x, z):
    """Window pixel of the world point (x, 0, z), as the sample draws it."""
    m = state["camera"]["view_projection"]  # column-major
    v = (x, 0.0, z, 1.0)
    clip = [sum(m[c * 4 + r] * v[c] for c in range(4)) for r in range(4)]
    if clip[3] <= 1e-6:
        return None
    w = state["window"]["width"]
    h = state["window"]["height"]
    return ((clip[0] / clip[3] * 0.5 + 0.5) * w, (0.5 - clip[1] / clip[3] * 0.5) * h)


def clickable_pixel(state, x, z):
    p = project(state, x, z)
    if p is None:
        fail(f"world point ({x}, {z}) is behind the camera")
    px, py = round(p[0]), round(p[1])
    w, h = state["window"]["width"], state["window"]["height"]
    if not (5 <= px < w - 5 and 5 <= py < h - 5):
        fail(f"world point ({x}, {z}) projects to ({px}, {py}), outside the {w}x{h} window")
    for x0, y0, x1, y1 in state["ui_rects"]:
        if x0 - 5 <= px <= x1 + 5 and y0 - 5 <= py <= y1 + 5:
            fail(f"world point ({x}, {z}) projects to ({px}, {py}), under a panel "
                 f"({x0:.0f}, {y0:.0f})-({x1:.0f}, {y1:.0f})")
    return px, py


def xdotool(display, *args):
    env = dict(os.environ, DISPLAY=display)
    r = subprocess.run(["xdotool", *args], env=env, capture_output=True, text=True, timeout=20)
    if r.returncode != 0:
        fail(f"xdotool {' '.join(args)} failed: {r.stderr.strip()}")
    return r.stdout


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


def read_png_rgb(path):
    """(width, height, rows) of an 8-bit RGB or RGBA PNG, rows[y][x] = (r, g, b)."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return None
    pos, idat, w, h, channels = 8, b"", 0, 0, 0
    while pos + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or ctype not in (2, 6) or interlace:
                return None
            channels = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = w * channels
    rows, prev = [], bytearray(stride)
    for y in range(h):
        kind = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 255
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(w)])
        prev = line
    return w, h, rows


def to_segment(p, a, b):
    """Distance from p to the segment ab (2D)."""
    ab = (b[0] - a[0], b[1] - a[1])
    ll = ab[0] ** 2 + ab[1] ** 2
    u = 0.0 if ll == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / ll))
    return dist(p, (a[0] + u * ab[0], a[1] + u * ab[1]))


def check_footprints(state, shot_path, problems):
    """The footsteps the state records: enough, alternating, on the ground,
    beside the trail walked, and drawn in their side's colour in the screenshot."""
    c = state["character"]
    prints = c.get("footprints", [])
    total = c.get("footprints_total", 0)
    walked = 0.0
    at = (0.0, 0.0)
    for t in c["targets"]:
        walked += dist(at, t["position"])
        at = t["position"]
    print(f"footprints: {total} plants over {walked:.1f} m of straight lines between targets "
          f"({len(prints)} kept)")
    # A plant at least every 1 m walked (a walking step is 0.5-0.9 m).
    if total < walked / 1.0:
        problems.append(f"{total} footsteps recorded over {walked:.1f} m walked")
    if len(prints) < 2:
        return
    alternating = sum(1 for a, b in zip(prints, prints[1:]) if a["side"] != b["side"])
    if alternating < 0.9 * (len(prints) - 1):
        problems.append(f"only {alternating} of {len(prints) - 1} consecutive footsteps "
                        "change side")
    # Where the character walked: within 0.4 m of its trail (the root every
    # 5 cm; a foot lands beside the root and at most half a step ahead).
    trail = [tuple(p) for p in c.get("trail", [])]
    if len(trail) < 2:
        problems.append("the state has no trail")
        return
    for f in prints:
        x, y, z = f["position"]
        if abs(y) > 0.02:
            problems.append(f"a footstep at ({x:.2f}, {y:.3f}, {z:.2f}) is not on the ground")
            break
        off = min(to_segment((x, z), a, b) for a, b in zip(trail, trail[1:]))
        if off > 0.4:
            problems.append(f"a footstep at ({x:.2f}, {z:.2f}) is {off:.2f} m from the trail walked")
            break
    # Drawn: at the heel of each footstep not under the standing character
    # (the last six), most pixels of a 3x3 block are the side's colour, left
    # blue, right red, in the last frame.
    png = read_png_rgb(shot_path) if os.path.exists(shot_path) else None
    if png is None:
        problems.append(f"cannot read {shot_path} as an 8-bit RGB PNG")
        return
    w, h, rows = png
    sx = w / state["window"]["width"]
    sy = h / state["window"]["height"]
    checked = matched = 0
    for f in prints[:-6]:
        p = project(state, f["position"][0], f["position"][2])
        if p is None:
            continue
        px, py = round(p[0] * sx), round(p[1] * sy)
        if not (2 <= px < w - 2 and 2 <= py < h - 2):
            continue
        if any(x0 - 4 <= p[0] <= x1 + 4 and y0 - 4 <= p[1] <= y1 + 4
               for x0, y0, x1, y1 in state["ui_rects"]):
            continue
        left = f["side"] == "left"
        good = 0
        for dy in (-1, 0, 1):
            for dx in (-1, 0, 1):
                r, g, b = rows[py + dy][px + dx]
                good += (b > r + 60) if left else (r > b + 60 and r > g + 40)
        checked += 1
        matched += good >= 5
    print(f"footprints drawn: {matched} of {checked} checked heels show their side's colour")
    if checked < 5:
        problems.append(f"only {checked} footsteps could be looked for in the screenshot")
    elif matched < 0.7 * checked:
        problems.append(f"only {matched} of {checked} footsteps are drawn in their side's "
                        "colour in the screenshot")


def dist(a, b):
    return ((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2) ** 0.5


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--exe", required=True, help="the walk_to_click binary")
    ap.add_argument("--out", required=True, help="folder for the state, screenshot and logs")
    ap.add_argument("--character", default="", help="a glTF/BVH file (default: --builtin)")
    ap.add_argument("--data-file", default="",
                    help="a file of the test data: $GAIT_TEST_DATA/FILE, else "
                         "SOURCE/../shared/data/FILE; skipped without it (failed under CI)")
    ap.add_argument("--source-dir", default=os.path.join(os.path.dirname(__file__), "..", ".."),
                    help="the project root, for --data-file")
    ap.add_argument("--time-scale", default="2", help="the sample's --time-scale")
    args = ap.parse_args()

    if args.data_file:
        env_dir = os.environ.get("GAIT_TEST_DATA", "")
        data_dir = env_dir or os.path.join(args.source_dir, "..", "shared", "data")
        path = os.path.join(data_dir, args.data_file)
        if not os.path.isfile(path):
            skip_or_fail(f"test data not found: {path} (put the data at ../shared/data beside "
                         "the project root or set GAIT_TEST_DATA)")
        args.character = os.path.realpath(path)
    for tool in ("Xvfb", "xdotool"):
        if shutil.which(tool) is None:
            skip_or_fail(f"{tool} is not installed (scripts/install-deps.sh installs it)")
    os.makedirs(args.out, exist_ok=True)
    state_path = os.path.join(args.out, "state.json")
    shot_path = os.path.join(args.out, "click_test.png")
    for p in (state_path, shot_path):
        if os.path.exists(p):
            os.remove(p)

    t0 = time.time()
    xvfb, display = start_xvfb(os.path.join(args.out, "xvfb.log"))
    sample = None
    try:
        env = dict(os.environ, DISPLAY=display, LIBGL_ALWAYS_SOFTWARE="1")
        env.pop("WAYLAND_DISPLAY", None)
        cmd = [args.exe, args.character or "--builtin", "--state-out", state_path,
               "--screenshot", shot_path, "--time-scale", args.time_scale, "--msaa", "0"]
        print("running:", " ".join(cmd), "on", display)
        log = open(os.path.join(args.out, "sample.log"), "w")
        sample = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT)

        state = wait_state(state_path, "the character to be ready (import and bake)",
                           lambda s: s.get("ready") or s.get("error"), 60, sample)
        if not state.get("ready"):
            fail(f"the sample could not load the character: {state.get('error')}")
        print(f"ready after {time.time() - t0:.1f} s: {state['source']}")
        window = xdotool(display, "search", "--sync", "--name", "^Gait walk_to_click$").split()
        if not window:
            fail("no window named 'Gait walk_to_click'")
        wid = window[0]

        expected = []   # (aimed point, kind)
        finals = []     # (target, position where the character stood)

        def walk_done(s, count):
            c = s.get("character") or {}
            t = c.get("targets", [])
            return (len(t) == count and all(x["reached"] for x in t[-1:]) and
                    c.get("state") == "standing")

        for x, z in CLICKS:
            px, py = clickable_pixel(state, x, z)
            xdotool(display, "mousemove", "--window", wid, str(px), str(py), "click", "1")
            expected.append(((x, z), "target"))
            state = wait_state(state_path, f"the walk to ({x}, {z})",
                               lambda s: walk_done(s, len(expected)), 40, sample)
            c = state["character"]
            finals.append(((x, z), tuple(c["position"])))
            print(f"  click ({x:5.2f}, {z:5.2f}) at pixel ({px}, {py}): stood at "
                  f"({c['position'][0]:.3f}, {c['position'][1]:.3f}) after "
                  f"{time.time() - t0:.1f} s")

        # One plain click, then shift-clicks that append waypoints, all
        # given before the character gets far (it replans each time).
        steps = []
        for i, (x, z) in enumerate(SHIFT_PATH):
            px, py = clickable_pixel(state, x, z)
            steps += ["mousemove", "--window", wid, str(px), str(py), "click", "1"]
            expected.append(((x, z), "target" if i == 0 else "waypoint"))
        xdotool(display, *steps[:7])
        xdotool(display, "keydown", "shift", *steps[7:], "keyup", "shift")
        state = wait_state(state_path, "the shift-click path",
                           lambda s: walk_done(s, len(expected)), 60, sample)
        c = state["character"]
        finals.append((SHIFT_PATH[-1], tuple(c["position"])))
        print(f"  shift-click path of {len(SHIFT_PATH)}: stood at ({c['position'][0]:.3f}, "
              f"{c['position'][1]:.3f}) after {time.time() - t0:.1f} s")

        # A walk with L held and the mouse on a point ahead and to the left:
        # the chest turns toward the mouse (the follower's facing is set
        # toward it each frame), and back along the path once L is let go.
        (tx, tz), (mx, mz) = FACE_WALK
        px, py = clickable_pixel(state, tx, tz)
        xdotool(display, "mousemove", "--window", wid, str(px), str(py), "click", "1")
        expected.append(((tx, tz), "target"))
        fx, fy = clickable_pixel(state, mx, mz)
        xdotool(display, "mousemove", "--window", wid, str(fx), str(fy), "keydown", "l")
        # The chest sways with every step (CesiumMan's by +-10 degrees): the
        # median of the looks while the walk is between FACE_WINDOW_Z, after
        # its first turn and before it slows down to stop.
        errs, asked = [], []
        deadline = time.time() + 30
        while time.time() < deadline:
            if sample.poll() is not None:
                fail(f"the sample exited ({sample.returncode}) during the walk facing the mouse")
            s_ = read_state(state_path)
            c = (s_ or {}).get("character") or {}
            if c.get("state") == "walking" and c.get("asked_facing") is not None:
                z = c["position"][1]
                if FACE_WINDOW_Z[1] < z < FACE_WINDOW_Z[0]:
                    want = math.atan2(mx - c["position"][0], mz - z)
                    errs.append(abs(math.degrees(math.remainder(c["chest_heading"] - want,
                                                                2 * math.pi))))
                    asked.append(abs(math.degrees(math.remainder(c["asked_facing"] - want,
                                                                 2 * math.pi))))
                elif z <= FACE_WINDOW_Z[1]:
                    break
            time.sleep(0.03)
        if len(errs) < 3:
            fail(f"only {len(errs)} looks at the walk facing the mouse between z = "
                 f"{FACE_WINDOW_Z[0]} and {FACE_WINDOW_Z[1]}")
        face_err = sorted(errs)[len(errs) // 2]
        print(f"  walk facing the mouse at ({mx}, {mz}): chest {face_err:.1f} deg off it "
              f"(median of {len(errs)} looks, {min(errs):.1f}-{max(errs):.1f}), the "
              f"follower's facing {max(asked):.1f} deg off at most")
        xdotool(display, "keyup", "l")
        state = wait_state(state_path, "the walk facing the mouse to end",
                           lambda s: walk_done(s, len(expected)), 40, sample)
        c = state["character"]
        finals.append(((tx, tz), tuple(c["position"])))
        # The release comes through the window system: wait for it.
        deadline = time.time() + 10
        released = False
        while time.time() < deadline and not released:
            s_ = read_state(state_path)
            released = s_ is not None and (s_.get("character") or {}).get("asked_facing",
                                                                           0.0) is None
            time.sleep(0.05)

        xdotool(display, "key", "Escape")  # to the window under the pointer
        try:
            code = sample.wait(timeout=20)
        except subprocess.TimeoutExpired:
            fail("the sample did not quit on Escape")
        if code != 0:
            fail(f"the sample exited with {code} (see {args.out}/sample.log)")
    finally:
        if sample is not None and sample.poll() is None:
            sample.send_signal(signal.SIGTERM)
            try:
                sample.wait(timeout=5)
            except subprocess.TimeoutExpired:
                sample.kill()
        xvfb.terminate()
        try:
            xvfb.wait(timeout=5)
        except subprocess.TimeoutExpired:
            xvfb.kill()

    state = read_state(state_path)
    if state is None or "character" not in state:
        fail("no final state was written")
    targets = state["character"]["targets"]
    problems = []
    if len(targets) != len(expected):
        problems.append(f"{len(targets)} targets recorded, {len(expected)} clicked")
    print("target              kind      recorded at        closest  reached")
    for (aim, kind), t in zip(expected, targets):
        rec = t["position"]
        kind_seen = "waypoint" if t["waypoint"] else "target"
        print(f"  ({aim[0]:5.2f}, {aim[1]:5.2f})  {kind:8s}  ({rec[0]:6.3f}, {rec[1]:6.3f})  "
              f"{t['closest']:.3f} m  {t['reached']}")
        if kind_seen != kind:
            problems.append(f"({aim[0]}, {aim[1]}) was a {kind} click but recorded as a {kind_seen}"
                            " (shift did not come through)")
        if dist(aim, rec) > CLICK_TOL_M:
            problems.append(f"click aimed at ({aim[0]}, {aim[1]}) landed at ({rec[0]:.3f}, "
                            f"{rec[1]:.3f}), {dist(aim, rec):.3f} m off")
        if t["replaced"]:
            problems.append(f"({aim[0]}, {aim[1]}) was dropped before it was reached")
        if not t["reached"] or t["closest"] > REACH_M:
            problems.append(f"the character came only within {t['closest']:.3f} m of "
                            f"({aim[0]}, {aim[1]}) (limit {REACH_M} m)")
    for aim, stood in finals:
        if dist(aim, stood) > REACH_M:
            problems.append(f"after walking to ({aim[0]}, {aim[1]}) the character stood "
                            f"{dist(aim, stood):.3f} m away (limit {REACH_M} m)")
    if face_err > FACE_TOL_DEG:
        problems.append(f"holding L, the chest faced {face_err:.1f} deg away from the mouse "
                        f"(limit {FACE_TOL_DEG})")
    if not released:
        problems.append("after L was let go the follower still had a fixed facing")
    final = state["character"]
    if final["state"] != "standing":
        problems.append(f"at exit the character was {final['state']}, not standing")
    size = png_size(shot_path) if os.path.exists(shot_path) else None
    if size is None:
        problems.append(f"no PNG screenshot at {shot_path}")
    elif size != (state["window"]["framebuffer_width"], state["window"]["framebuffer_height"]):
        problems.append(f"screenshot is {size[0]}x{size[1]}, the window "
                        f"{state['window']['framebuffer_width']}x"
                        f"{state['window']['framebuffer_height']}")
    if size is not None:
        check_footprints(state, shot_path, problems)
    if problems:
        fail("\n  ".join([""] + problems))
    print(f"PASS in {time.time() - t0:.1f} s; screenshot {shot_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
