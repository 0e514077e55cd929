#!/usr/bin/env bash
# Makes the walk_to_click pictures in docs/images/sample_*.png:
#   sample_walking.png       the character on a clicked path (the first-run view)
#   sample_overlays.png      close-up: foot phases, lock points, IK goals, leg capsules
#   sample_valid_region.png  the valid-region slice with the current point while turning
#   sample_facing.png        walking with the chest turned toward a point (script `face`,
#                            as holding L does toward the mouse)
# Two scripted runs of the sample under a private Xvfb (Mesa software GL),
# with a fixed frame time so the pictures do not depend on the machine's speed.
# The characters are CesiumMan (skinned mesh) and CMU 02_01 (BVH, capsule
# body) from the test data ($GAIT_TEST_DATA or ../shared/data), or the
# built-in walker without it.
#
# Usage: scripts/screenshots.sh [BUILD_DIR]   (default: build/default; the
# sample is built there if missing). GAIT_SCREENSHOTS="facing" (any of
# walking, overlays, facing) makes only those.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build/default}"
exe="$build/bin/walk_to_click"
out="$root/docs/images"

for tool in Xvfb; do
  command -v "$tool" >/dev/null || { echo "screenshots: $tool is missing (scripts/install-deps.sh)" >&2; exit 1; }
done
if [ ! -x "$exe" ]; then
  cmake --build "$build" --target walk_to_click
fi

data="${GAIT_TEST_DATA:-$root/../shared/data}"
# The skinned glTF for the walking and valid-region pictures, a BVH clip
# (drawn as a capsule body, with well-separated foot phases) for the overlays.
mesh_character=(--builtin)
bvh_character=(--builtin)
if [ -f "$data/gltf/CesiumMan.glb" ]; then mesh_character=("$data/gltf/CesiumMan.glb"); fi
if [ -f "$data/bvh/cmu_02_01_walk.bvh" ]; then bvh_character=("$data/bvh/cmu_02_01_walk.bvh"); fi
if [ "${mesh_character[0]}" = --builtin ] || [ "${bvh_character[0]}" = --builtin ]; then
  echo "screenshots: test data missing at $data; using the built-in walker" >&2
fi

tmp="$(mktemp -d)"
xvfb_pid=""
cleanup() {
  if [ -n "$xvfb_pid" ]; then kill "$xvfb_pid" 2>/dev/null || true; wait "$xvfb_pid" 2>/dev/null || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT

# A private X server; -displayfd writes the display number it picked.
Xvfb -displayfd 3 -screen 0 1280x720x24 -nolisten tcp -noreset 3>"$tmp/display" >"$tmp/xvfb.log" 2>&1 &
xvfb_pid=$!
for _ in $(seq 100); do
  [ -s "$tmp/display" ] && break
  sleep 0.1
done
[ -s "$tmp/display" ] || { echo "screenshots: Xvfb did not start:" >&2; cat "$tmp/xvfb.log" >&2; exit 1; }
display=":$(tr -d '[:space:]' <"$tmp/display")"

mkdir -p "$out"
run() {  # run SCRIPT CHARACTER...
  local script="$1"
  shift
  DISPLAY="$display" LIBGL_ALWAYS_SOFTWARE=1 "$exe" "$@" \
    --script "$script" --fixed-dt 0.0333333 --state-out "$tmp/state.json"
}

# Times are seconds on the sample's clock (from when the bake is done).
cat >"$tmp/mesh.script" <<EOF
# Walking: a clicked target and three shift-clicked waypoints; the path,
# shadow and the motion read-out.
0    overlay all off
0    overlay shadow on
0    overlay path on
0    overlay params on
0    overlay quality on
0    camera 200 32 7 0 2.8
0.3  click 2.5 2.5
0.3  shift-click 0.5 5.5
0.3  shift-click -2.5 4
0.3  shift-click -1 0.5
4.4  screenshot $out/sample_walking.png
# The valid region while the path turns.
4.5  overlay phase on
4.5  overlay region on
4.5  follow on
4.5  camera 40 38 7.5
9.6  screenshot $out/sample_valid_region.png
9.7  quit
EOF
cat >"$tmp/bvh.script" <<EOF
# Overlays, close up on the feet.
0    overlay all on
0    overlay region off
0    overlay skeleton off
0    camera 70 16 4
0    follow on
0.3  click 2.5 2.5
0.3  shift-click 0.5 5.5
2.4  screenshot $out/sample_overlays.png
2.5  quit
EOF

cat >"$tmp/facing.script" <<EOF
# Walking along +Z with the chest toward a point ahead and to the right:
# the legs face as far as the valid region allows, the spine the rest.
0    overlay all off
0    overlay shadow on
0    overlay skeleton on
0    overlay path on
0    camera 200 55 4
0    follow on
0.3  click 0 6
0.3  face -4 5
2.8  screenshot $out/sample_facing.png
2.9  quit
EOF

only="${GAIT_SCREENSHOTS:-walking overlays facing}"
case " $only " in *" walking "*) run "$tmp/mesh.script" "${mesh_character[@]}" ;; esac
case " $only " in *" overlays "*) run "$tmp/bvh.script" "${bvh_character[@]}" ;; esac
case " $only " in *" facing "*) run "$tmp/facing.script" "${bvh_character[@]}" ;; esac
ls -l "$out"/sample_*.png
