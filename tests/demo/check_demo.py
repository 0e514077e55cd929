#!/usr/bin/env python3
"""Runs `gait demo --out DIR` (README command one's job) and checks that every
output file exists and parses."""
import json, pathlib, shutil, struct, subprocess, sys

gait, out = sys.argv[1], pathlib.Path(sys.argv[2])
shutil.rmtree(out, ignore_errors=True)
run = subprocess.run([gait, "demo", "--out", str(out)], capture_output=True, text=True)
print(run.stdout[-3000:])
if run.returncode != 0:
    print(run.stderr, file=sys.stderr)
    sys.exit(f"gait demo exited with {run.returncode}")
for line in ("== analyze", "== bake", "== follow", "== summary", "coverage:", "showcase path:",
             "contacts:"):
    assert line in run.stdout, f"demo output lacks '{line}'"
analysis = json.loads((out / "analysis.json").read_text())
assert analysis["frames"] == 37 and abs(analysis["fps"] - 30) < 0.5, analysis
bake = json.loads((out / "bake.json").read_text())
# The default box: 25 turns x 16 strides x 19 facings x 6 cadences, then the refinement.
assert bake["grid_samples"] == 25 * 16 * 19 * 6 and bake["samples"] > bake["grid_samples"], bake
assert bake["threads"] >= 1, bake
assert bake["backward"]["samples"] >= bake["grid_samples"] and bake["backward"]["valid"] > 0, bake
report = json.loads((out / "follow_report.json").read_text())
for key in ("arrived", "final_error_m", "foot_skate_cm_s", "foot_skate_contact_cm_s", "planted_drift_mm",
            "joint_speed_peak_ratio", "pop_ticks", "standing_motion_mm", "baseline_b0", "baseline_b1"):
    assert key in report, key
assert report["nan_count"] == 0
asset = (out / "asset.gait").read_bytes()
assert asset[:4] == b"GAIT" and struct.unpack("<I", asset[4:8])[0] == 3
glb = (out / "motion.glb").read_bytes()
assert glb[:4] == b"glTF" and struct.unpack("<I", glb[8:12])[0] == len(glb)
maps = sorted((out / "maps").glob("*.png"))
assert len(maps) >= 3, maps
for m in maps:
    assert m.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", m
print(f"demo outputs OK: {len(maps)} maps, {len(asset)} byte asset, {len(glb)} byte glb")
