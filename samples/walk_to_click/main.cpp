// walk_to_click: click on the ground and a character walks there, turning
// and slowing, with its feet planted. See README.md beside this file.
#include <cstdio>
#include <sstream>

#include <CLI/CLI.hpp>

#include "app.h"

int main(int argc, char** argv) {
  using gait::sample::AppOptions;
  AppOptions o;
  CLI::App cli{"Gait walk_to_click: click the ground, the character walks there"};
  std::string file;
  bool builtin = false;
  std::vector<int> grid{19, 16, 13, 5};
  int refine = 1;
  float facing_deg = 0.0f;
  std::string overlays;
  std::vector<float> camera;
  cli.add_option("file", file, "glTF 2.0 (.gltf/.glb) or BVH (.bvh) walk clip");
  cli.add_flag("--builtin", builtin, "the built-in procedural walker (the default without a file)");
  cli.add_option("--clip", o.load.clip, "glTF animation name (default: Walking/Walk or the first)");
  cli.add_option("--legs", o.load.legs,
                 "leg joints: hips=H,left=UPPER:LOWER:FOOT[:TOE],right=UPPER:LOWER:FOOT[:TOE]");
  cli.add_option("--grid", grid, "bake grid points per axis: TURN STRIDE FACING CADENCE")
      ->expected(4)
      ->capture_default_str();
  cli.add_option("--refine", refine, "bake refinement passes near the valid boundary")
      ->capture_default_str();
  cli.add_option("--min-quality", o.min_quality, "minimum quality of the deformations used [0, 1]")
      ->check(CLI::Range(0.0f, 1.0f))
      ->capture_default_str();
  cli.add_option("--speed", o.speed, "maximum (cruise) speed, m/s")
      ->check(CLI::Range(0.05f, 5.0f))
      ->capture_default_str();
  auto* facing_opt = cli.add_option("--facing", facing_deg,
                                    "fixed facing yaw in degrees (default: face along the path)");
  cli.add_option("--time-scale", o.time_scale, "simulation speed factor")
      ->check(CLI::Range(0.05f, 10.0f))
      ->capture_default_str();
  cli.add_option("--script", o.script, "replay the timed clicks of this file (see README.md)")
      ->check(CLI::ExistingFile);
  cli.add_option("--screenshot", o.screenshot, "write the last frame to this PNG at exit");
  cli.add_option("--frames", o.frames, "quit after N frames once the character is ready")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--state-out", o.state_out,
                 "write the character's position and target (JSON) each second and at exit");
  cli.add_option("--fixed-dt", o.fixed_dt,
                 "advance every frame by this many seconds instead of the wall clock")
      ->check(CLI::Range(0.0f, 0.1f));
  cli.add_option("--width", o.width, "window width (screen pixels)")->capture_default_str();
  cli.add_option("--height", o.height, "window height (screen pixels)")->capture_default_str();
  cli.add_option("--overlays", overlays,
                 "comma-separated overlays to show, 'all' or 'none' (phase, locks, ik, capsules, "
                 "path, footprints, params, quality, region, shadow, skeleton)");
  cli.add_option("--camera", camera, "camera yaw and pitch (degrees) and distance (m)")->expected(3);
  cli.add_flag("--follow", o.follow_camera, "the camera follows the character");
  cli.add_flag("--hide-panel", o.hide_panel, "hide the control panel");
  cli.add_option("--msaa", o.msaa, "multisample anti-aliasing samples (0 = off)")
      ->check(CLI::Range(0, 16))
      ->capture_default_str();
  CLI11_PARSE(cli, argc, argv);

  if (builtin && !file.empty()) {
    std::fprintf(stderr, "walk_to_click: give a file or --builtin, not both\n");
    return 2;
  }
  o.load.path = file;
  if (grid.size() != 4 || grid[0] < 2 || grid[1] < 2 || grid[2] < 1 || grid[3] < 1) {
    std::fprintf(stderr, "walk_to_click: --grid needs 4 counts (turn, stride >= 2; facing, cadence >= 1)\n");
    return 2;
  }
  o.load.box.turn.count = grid[0];
  o.load.box.stride.count = grid[1];
  o.load.box.facing.count = grid[2];
  o.load.box.cadence.count = grid[3];
  o.load.box.refine_levels = refine;
  if (*facing_opt) o.facing = facing_deg * gait::kPi / 180.0f;
  if (!camera.empty())
    o.camera = gait::Vec3(camera[0] * gait::kPi / 180.0f, camera[1] * gait::kPi / 180.0f, camera[2]);
  if (!overlays.empty()) {
    o.overlays.set("all", false);
    if (overlays != "none") {
      std::stringstream in(overlays);
      for (std::string name; std::getline(in, name, ',');)
        if (!o.overlays.set(name, true)) {
          std::fprintf(stderr, "walk_to_click: --overlays: unknown overlay '%s'\n", name.c_str());
          return 2;
        }
    }
  }
  gait::sample::App app(std::move(o));
  return app.run();
}
