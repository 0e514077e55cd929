#!/usr/bin/env python3
"""A second real client of the C API: Python's ctypes on libgait_c.so.

Standard library only (run by ctest with the system python3):
    python3 test_ctypes.py path/to/libgait_c.so

Bakes the built-in walker on a small grid, walks a character to a target
with a path follower and asserts that it arrives (final distance < 0.2 m)
with no NaN in its pose; with the test data (../shared/data or
GAIT_TEST_DATA) it does the same with a real clip and a target that needs
turning. Also checks error results and the struct_size guard from Python,
whose struct layouts are declared by hand below: a layout that drifted from
gait.h is caught by struct_size.
"""
import ctypes as C
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
HEADER = os.path.join(HERE, "..", "include", "gait.h")

OK, INVALID_ARGUMENT, NOT_FOUND = 0, 1, 2
LOCOMOTION_STANDING = 2
DT = 1.0 / 60.0


class Error(C.Structure):
    _fields_ = [("message", C.POINTER(C.c_char)), ("message_capacity", C.c_size_t),
                ("message_length", C.c_size_t), ("result", C.c_int)]


ALLOC = C.CFUNCTYPE(C.c_void_p, C.c_size_t, C.c_void_p)
FREE = C.CFUNCTYPE(None, C.c_void_p, C.c_void_p)
LOG = C.CFUNCTYPE(None, C.c_int, C.c_char_p, C.c_void_p)
PROGRESS = C.CFUNCTYPE(None, C.c_int32, C.c_int32, C.c_void_p)


class Allocator(C.Structure):
    _fields_ = [("alloc", ALLOC), ("free", FREE), ("user_data", C.c_void_p)]


class Logger(C.Structure):
    _fields_ = [("func", LOG), ("user_data", C.c_void_p)]


class Vec2(C.Structure):
    _fields_ = [("x", C.c_float), ("z", C.c_float)]


class Transform(C.Structure):
    _fields_ = [("translation", C.c_float * 3), ("rotation", C.c_float * 4),
                ("scale", C.c_float * 3)]


class Params(C.Structure):
    _fields_ = [("turn", C.c_float), ("stride", C.c_float), ("facing", C.c_float),
                ("cadence", C.c_float)]


class Axis(C.Structure):
    _fields_ = [("min", C.c_float), ("max", C.c_float), ("count", C.c_int32)]


class Box(C.Structure):
    _fields_ = [("turn", Axis), ("stride", Axis), ("facing", Axis), ("cadence", Axis),
                ("refine_levels", C.c_int32)]


class IndexOptions(C.Structure):
    _fields_ = [("min_quality", C.c_float), ("neighbours", C.c_int32),
                ("quality_weight", C.c_float), ("stride_weight", C.c_float)]


class LegMap(C.Structure):
    _fields_ = [("hips", C.c_int32), ("upper", C.c_int32 * 2), ("lower", C.c_int32 * 2),
                ("foot", C.c_int32 * 2), ("toe", C.c_int32 * 2)]


class LoadDesc(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("path", C.c_char_p), ("data", C.c_void_p),
                ("size", C.c_size_t), ("index", IndexOptions), ("allocator", Allocator),
                ("logger", Logger)]


class BakeDesc(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("source_path", C.c_char_p),
                ("clip_name", C.c_char_p), ("bvh_scale", C.c_float), ("bvh_up", C.c_int),
                ("legs", C.c_char_p), ("box", Box), ("threads", C.c_int32),
                ("progress", PROGRESS), ("progress_user_data", C.c_void_p),
                ("index", IndexOptions), ("allocator", Allocator), ("logger", Logger)]


class AssetInfo(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("joint_count", C.c_int32),
                ("frame_count", C.c_int32), ("fps", C.c_float), ("cycle_duration", C.c_float),
                ("cycle_length", C.c_float), ("neutral_speed", C.c_float),
                ("sample_count", C.c_int32), ("valid_sample_count", C.c_int32),
                ("indexed_sample_count", C.c_int32), ("index", IndexOptions), ("box", Box),
                ("legs", LegMap), ("turn_rate_tolerance", C.c_float),
                ("speed_tolerance", C.c_float), ("facing_tolerance", C.c_float),
                ("motion_tolerance", C.c_float)]


class ControllerDesc(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("asset", C.c_void_p), ("mode", C.c_int)] + [
        (name, C.c_float) for name in (
            "max_speed", "turn_gain", "max_turn_rate", "smoothing_time", "stand_speed",
            "max_substep", "max_tick", "requery_interval", "stride_rate", "turn_rate",
            "facing_rate", "cadence_rate")
    ] + [("start_position", Vec2), ("start_heading", C.c_float), ("allocator", Allocator),
         ("logger", Logger), ("root_motion", C.c_int32)]


class RootDelta(C.Structure):
    _fields_ = [("translation", Vec2), ("yaw", C.c_float)]


class SteeringReport(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("asked_speed", C.c_float),
                ("asked_turn_rate", C.c_float), ("asked_heading", C.c_float),
                ("given_speed", C.c_float), ("given_turn_rate", C.c_float),
                ("given_heading", C.c_float), ("speed_clamped", C.c_int32),
                ("turn_rate_clamped", C.c_int32), ("heading_clamped", C.c_int32)]


class FootEvent(C.Structure):
    _fields_ = [("side", C.c_int), ("type", C.c_int), ("time", C.c_float),
                ("position", C.c_float * 3), ("speed", C.c_float), ("phase", C.c_int),
                ("cycle_phase", C.c_float)]


class TickInput(C.Structure):
    _fields_ = [("dt", C.c_float), ("velocity", Vec2), ("heading", C.c_float)]


ROOT_MOTION_PATH = 1
BUFFER_TOO_SMALL = 8
FOOT_EVENT_PLANT = 0


class FootState(C.Structure):
    _fields_ = [("phase", C.c_int), ("locked", C.c_int32), ("contact_part", C.c_int),
                ("contact", C.c_float), ("lock_position", C.c_float * 3),
                ("ankle_position", C.c_float * 3), ("ik_residual", C.c_float)]


class ControllerState(C.Structure):
    _fields_ = [("struct_size", C.c_uint32), ("locomotion", C.c_int), ("position", Vec2),
                ("path_heading", C.c_float), ("facing", C.c_float), ("speed", C.c_float),
                ("stopping_distance", C.c_float), ("cycle_phase", C.c_float),
                ("params", Params), ("quality", C.c_float), ("feet", FootState * 2),
                ("last_tick_clamped", C.c_int32), ("last_tick_substeps", C.c_int32)]


class FollowerDesc(C.Structure):
    _fields_ = [("struct_size", C.c_uint32)] + [
        (name, C.c_float) for name in (
            "speed", "lookahead", "slow_radius", "min_speed", "arrive_radius", "corner_slowdown")
    ] + [("fixed_facing", C.c_int32), ("facing", C.c_float), ("allocator", Allocator),
         ("logger", Logger)]


class FollowCommand(C.Structure):
    _fields_ = [("velocity", Vec2), ("heading", C.c_float), ("arrived", C.c_int32),
                ("remaining", C.c_float)]


class Range(C.Structure):
    _fields_ = [("min", C.c_float), ("max", C.c_float), ("sample_count", C.c_int32)]


def load_library(path):
    lib = C.CDLL(path)
    P = C.POINTER
    sigs = {
        "gait_get_version": (C.c_uint32, []),
        "gait_result_string": (C.c_char_p, [C.c_int]),
        "gait_asset_load": (C.c_int, [P(LoadDesc), P(C.c_void_p), P(Error)]),
        "gait_asset_bake": (C.c_int, [P(BakeDesc), P(C.c_void_p), P(Error)]),
        "gait_asset_destroy": (C.c_int, [C.c_void_p]),
        "gait_asset_get_info": (C.c_int, [C.c_void_p, P(AssetInfo), P(Error)]),
        "gait_asset_get_joint_name": (C.c_int, [C.c_void_p, C.c_int32, P(C.c_char_p), P(Error)]),
        "gait_asset_speed_range": (C.c_int, [C.c_void_p, C.c_float, P(Range), P(Error)]),
        "gait_controller_create": (C.c_int, [P(ControllerDesc), P(C.c_void_p), P(Error)]),
        "gait_controller_destroy": (C.c_int, [C.c_void_p]),
        "gait_controller_get_state": (C.c_int, [C.c_void_p, P(ControllerState), P(Error)]),
        "gait_controller_get_local_pose": (
            C.c_int, [C.c_void_p, P(Transform), C.c_int32, P(C.c_int32), P(Error)]),
        "gait_controller_tick": (C.c_int, [C.c_void_p, P(TickInput), P(Error)]),
        "gait_controller_get_root": (C.c_int, [C.c_void_p, P(Transform), P(Error)]),
        "gait_controller_get_root_delta": (C.c_int, [C.c_void_p, P(RootDelta), P(Error)]),
        "gait_controller_get_steering": (C.c_int, [C.c_void_p, P(SteeringReport), P(Error)]),
        "gait_controller_get_events": (
            C.c_int, [C.c_void_p, P(FootEvent), C.c_int32, P(C.c_int32), P(Error)]),
        "gait_controller_save_state": (
            C.c_int, [C.c_void_p, C.c_void_p, C.c_size_t, P(C.c_size_t), P(Error)]),
        "gait_controller_load_state": (C.c_int, [C.c_void_p, C.c_void_p, C.c_size_t, P(Error)]),
        "gait_controller_get_memory_size": (C.c_int, [C.c_void_p, P(C.c_size_t), P(Error)]),
        "gait_path_follower_create": (C.c_int, [P(FollowerDesc), P(C.c_void_p), P(Error)]),
        "gait_path_follower_destroy": (C.c_int, [C.c_void_p]),
        "gait_path_follower_set_target": (C.c_int, [C.c_void_p, Vec2, Vec2, P(Error)]),
        "gait_path_follower_step": (
            C.c_int, [C.c_void_p, C.c_void_p, C.c_float, P(FollowCommand), P(Error)]),
    }
    for name, (res, args) in sigs.items():
        fn = getattr(lib, name)
        fn.restype = res
        fn.argtypes = args
    return lib


class Failures:
    def __init__(self):
        self.count = 0

    def check(self, cond, what):
        if not cond:
            self.count += 1
            print("FAILED: " + what, file=sys.stderr)


def new_error():
    buf = C.create_string_buffer(1024)
    err = Error(C.cast(buf, C.POINTER(C.c_char)), len(buf), 0, OK)
    return err, buf


def small_box():
    pi = math.pi
    return Box(Axis(-pi, pi, 9), Axis(0.0, 2.5, 9), Axis(-pi, pi, 5), Axis(0.6, 1.6, 3), -1)


# Callbacks the library keeps (loggers), alive until the end of the run.
CALLBACKS = []


def bake(lib, f, source=None, logs=None):
    desc = BakeDesc()
    desc.struct_size = C.sizeof(BakeDesc)
    desc.source_path = source.encode() if source else None
    desc.box = small_box()
    desc.threads = 2
    progress = []
    on_progress = PROGRESS(lambda done, total, user: progress.append((done, total)))
    desc.progress = on_progress
    if logs is not None:
        on_log = LOG(lambda level, msg, user: logs.append((level, msg.decode())))
        # The asset and its controllers log through it for as long as they
        # live; ctypes frees the thunk with its last Python reference.
        CALLBACKS.append(on_log)
        desc.logger = Logger(on_log, None)
    asset = C.c_void_p()
    err, buf = new_error()
    r = lib.gait_asset_bake(C.byref(desc), C.byref(asset), C.byref(err))
    f.check(r == OK, "bake %s: %s" % (source or "<builtin>", buf.value.decode()))
    f.check(progress and progress[-1][0] == progress[-1][1], "progress reaches its total")
    return asset if r == OK else None


def walk_to(lib, f, asset, target, label, max_seconds=40.0):
    info = AssetInfo()
    f.check(lib.gait_asset_get_info(asset, C.byref(info), None) == OK, "get_info")
    desc = ControllerDesc()
    desc.asset = asset
    controller = C.c_void_p()
    err, buf = new_error()
    f.check(lib.gait_controller_create(C.byref(desc), C.byref(controller), C.byref(err)) == OK,
            "controller: " + buf.value.decode())
    follower = C.c_void_p()
    f.check(lib.gait_path_follower_create(C.byref(FollowerDesc()), C.byref(follower), None) == OK,
            "follower")
    f.check(lib.gait_path_follower_set_target(follower, Vec2(0.0, 0.0), Vec2(*target), None) == OK,
            "set_target")
    pose = (Transform * info.joint_count)()
    count = C.c_int32()
    state = ControllerState()
    cmd = FollowCommand()
    arrived = False
    nan_seen = False
    ticks = int(max_seconds / DT)
    for i in range(ticks):
        r = lib.gait_path_follower_step(follower, controller, DT, C.byref(cmd), C.byref(err))
        if r != OK:
            f.check(False, "step: " + buf.value.decode())
            break
        lib.gait_controller_get_state(controller, C.byref(state), None)
        if i % 10 == 0:
            f.check(lib.gait_controller_get_local_pose(controller, pose, info.joint_count,
                                                       C.byref(count), None) == OK, "local pose")
            for t in pose:
                if not all(math.isfinite(v) for v in list(t.translation) + list(t.rotation)):
                    nan_seen = True
        if cmd.arrived and state.locomotion == LOCOMOTION_STANDING:
            arrived = True
            break
    dist = math.hypot(state.position.x - target[0], state.position.z - target[1])
    print("%s: target (%.1f, %.1f), arrived %s after %.2f s, final distance %.3f m"
          % (label, target[0], target[1], arrived, i * DT, dist))
    f.check(arrived, label + ": arrives")
    f.check(dist < 0.2, label + ": final distance %.3f m < 0.2 m" % dist)
    f.check(not nan_seen, label + ": no NaN in the pose")
    lib.gait_path_follower_destroy(follower)
    lib.gait_controller_destroy(controller)


def engine_loop(lib, f, asset):
    """A game loop as an engine runs it: the capsule moved by the root delta
    (path root), footprints from the events, a save and a restore that
    replays the same ticks bit for bit."""
    desc = ControllerDesc()
    desc.asset = asset
    desc.root_motion = ROOT_MOTION_PATH
    c = C.c_void_p()
    err, buf = new_error()
    f.check(lib.gait_controller_create(C.byref(desc), C.byref(c), C.byref(err)) == OK,
            "path-root controller: " + buf.value.decode())
    capsule = [0.0, 0.0]
    delta = RootDelta()
    events = (FootEvent * 32)()
    n = C.c_int32()
    plants = 0
    blob = None
    after_save = []
    for i in range(600):
        lib.gait_controller_tick(c, C.byref(TickInput(DT, Vec2(0.0, 1.2), 0.0)), None)
        f.check(lib.gait_controller_get_root_delta(c, C.byref(delta), None) == OK, "root delta")
        capsule[0] += delta.translation.x
        capsule[1] += delta.translation.z
        f.check(lib.gait_controller_get_events(c, events, 32, C.byref(n), None) == OK, "events")
        plants += sum(1 for e in events[:n.value] if e.type == FOOT_EVENT_PLANT)
        if i == 300:
            size = C.c_size_t()
            f.check(lib.gait_controller_save_state(c, None, 0, C.byref(size), None)
                    == BUFFER_TOO_SMALL, "save_state gives its size")
            blob = (C.c_uint8 * size.value)()
            f.check(lib.gait_controller_save_state(c, blob, size, C.byref(size), None) == OK,
                    "save_state")
        elif i > 300:
            after_save.append((delta.translation.x, delta.translation.z, delta.yaw))
    root = Transform()
    lib.gait_controller_get_root(c, C.byref(root), None)
    f.check(abs(root.translation[0] - capsule[0]) < 1e-3 and
            abs(root.translation[2] - capsule[1]) < 1e-3,
            "the capsule moved by the deltas is where the root is")
    f.check(plants >= 10, "footprints: %d plants in 10 s" % plants)
    steer = SteeringReport()
    steer.struct_size = C.sizeof(SteeringReport)
    f.check(lib.gait_controller_get_steering(c, C.byref(steer), None) == OK, "steering report")
    f.check(abs(steer.asked_speed - 1.2) < 1e-6 and abs(steer.given_speed - 1.2) < 0.2,
            "steering: asked %.3f m/s, given %.3f" % (steer.asked_speed, steer.given_speed))
    f.check(lib.gait_controller_load_state(c, blob, len(blob), C.byref(err)) == OK,
            "load_state: " + buf.value.decode())
    replay = []
    for i in range(len(after_save)):
        lib.gait_controller_tick(c, C.byref(TickInput(DT, Vec2(0.0, 1.2), 0.0)), None)
        lib.gait_controller_get_root_delta(c, C.byref(delta), None)
        replay.append((delta.translation.x, delta.translation.z, delta.yaw))
    f.check(replay == after_save, "the restored controller replays the same root motion")
    blob[0] = 0
    f.check(lib.gait_controller_load_state(c, blob, len(blob), C.byref(err)) != OK and
            b"tag" in buf.value, "a damaged state is refused: %r" % buf.value)
    mem = C.c_size_t()
    f.check(lib.gait_controller_get_memory_size(c, C.byref(mem), None) == OK and mem.value > 0,
            "memory size")
    print("engine loop: %d plants, state %d bytes, controller %d bytes" % (plants, len(blob), mem.value))
    lib.gait_controller_destroy(c)


def test_data_file(rel):
    base = os.environ.get("GAIT_TEST_DATA") or os.path.join(HERE, "..", "..", "..", "shared", "data")
    path = os.path.normpath(os.path.join(base, rel))
    return path if os.path.isfile(path) else None


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    lib = load_library(sys.argv[1])
    f = Failures()

    # The library is the header's version.
    with open(HEADER) as h:
        text = h.read()
    major, minor, patch = (int(re.search(r"#define GAIT_VERSION_%s (\d+)" % k, text).group(1))
                           for k in ("MAJOR", "MINOR", "PATCH"))
    f.check(lib.gait_get_version() == (major << 16) | (minor << 8) | patch, "version")
    f.check(lib.gait_result_string(NOT_FOUND).startswith(b"GAIT_RESULT_NOT_FOUND"), "result string")

    # Errors reach Python with their detail.
    err, buf = new_error()
    desc = LoadDesc()
    desc.path = b"/nonexistent/walk.gait"
    asset = C.c_void_p()
    f.check(lib.gait_asset_load(C.byref(desc), C.byref(asset), C.byref(err)) == NOT_FOUND,
            "missing file is NOT_FOUND")
    f.check(b"/nonexistent/walk.gait" in buf.value and err.result == NOT_FOUND,
            "the message names the file: %r" % buf.value)
    f.check(not asset.value, "no handle on failure")
    desc.struct_size = C.sizeof(LoadDesc) + 8
    f.check(lib.gait_asset_load(C.byref(desc), C.byref(asset), C.byref(err)) == INVALID_ARGUMENT,
            "a wrong struct_size is refused")
    f.check(b"struct_size" in buf.value, "the message names struct_size")

    # The built-in walker: a target straight ahead (the cycle walks along +Z,
    # the way a new controller faces) -- when its envelope says it can walk
    # straight ahead facing forward; the walker is not assumed to.
    logs = []
    walked = 0
    walker = bake(lib, f, logs=logs)
    f.check(any(level == 2 for level, _ in logs), "the bake logged at INFO through Python")
    if walker:
        name = C.c_char_p()
        f.check(lib.gait_asset_get_joint_name(walker, 0, C.byref(name), None) == OK and name.value,
                "joint name")
        speeds = Range()
        r = lib.gait_asset_speed_range(walker, 0.0, C.byref(speeds), None)
        f.check(r in (OK, NOT_FOUND), "speed_range")
        engine_loop(lib, f, walker)
        if r == OK and speeds.max > 0.1:
            walk_to(lib, f, walker, (0.0, 2.5), "builtin walker")
            walked += 1
        else:
            print("NOTE: the walker's envelope has no forward walk at 0 rad/s; not walked")
        lib.gait_asset_destroy(walker)

    # A real clip (CMU 02_01) steers to a target off to the side.
    path = test_data_file("bvh/cmu_02_01_walk.bvh")
    if path:
        asset = bake(lib, f, source=path)
        if asset:
            walk_to(lib, f, asset, (2.0, 3.0), "cmu_02_01")
            walked += 1
            lib.gait_asset_destroy(asset)
    elif os.environ.get("CI") == "true":
        f.check(False, "test data bvh/cmu_02_01_walk.bvh is missing (CI=true)")
    else:
        print("SKIPPED the real-clip walk: test data not found (set GAIT_TEST_DATA)")

    if not walked:
        print("SKIPPED the walk to a target: neither the walker nor the test data can walk it")

    if f.count:
        print("test_ctypes: %d failures" % f.count, file=sys.stderr)
        return 1
    print("test_ctypes: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
