// gait suite [FILE|--builtin] [--markdown OUT.md] [--json OUT.json] [--rate HZ]
//            [--min-quality Q] [--quality-weight W] [--summary OUT.md]
// The automated path-following scenarios, with baselines B0 and B1.
#include <algorithm>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "commands.h"

namespace gait::cli {

namespace {

// The Gait rows of a suite in the numbers a threshold should lower: pops
// (the largest, and the ticks of a joint faster than 1.5x the source's
// peak), the fastest joint, stance and contact skate and IK residual (means
// over the scenarios, and maxima).
struct SuiteSummary {
  int scenarios = 0;
  float pop_sum = 0.0f, pop_max = 0.0f;
  float stance_skate_sum = 0.0f, contact_skate_sum = 0.0f, joint_peak_sum = 0.0f;
  int pop_ticks = 0;
  float ik_residual_sum = 0.0f, ik_residual_max = 0.0f;
  void add(const FollowMeasures& m) {
    ++scenarios;
    pop_sum += m.pop_ratio;
    pop_max = std::max(pop_max, m.pop_ratio);
    stance_skate_sum += m.foot_skate_stance_cm_s;
    contact_skate_sum += m.foot_skate_contact_cm_s;
    joint_peak_sum += m.joint_speed_peak_ratio;
    pop_ticks += m.pop_ticks;
    ik_residual_sum += m.ik_max_residual_m;
    ik_residual_max = std::max(ik_residual_max, m.ik_max_residual_m);
  }
  float mean(float sum) const { return scenarios ? sum / scenarios : 0.0f; }
  float mean_pop() const { return mean(pop_sum); }
  float mean_stance_skate() const { return mean(stance_skate_sum); }
  float mean_contact_skate() const { return mean(contact_skate_sum); }
  float mean_joint_peak() const { return mean(joint_peak_sum); }
  float mean_ik_residual() const { return mean(ik_residual_sum); }
};

std::string fmt(float v, int digits = 2) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

void add_suite(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("suite", "run the path-following scenarios (Gait, B0, B1)");
  auto opts = std::make_shared<SourceOptions>();
  auto bopts = std::make_shared<BakeCliOptions>();
  auto md = std::make_shared<std::string>();
  auto json_out = std::make_shared<std::string>();
  auto summary_md = std::make_shared<std::string>();
  auto randoms = std::make_shared<int>(20);
  auto rate = std::make_shared<float>(60.0f);
  auto min_quality = std::make_shared<float>(ParamIndexOptions{}.min_quality);
  auto quality_weight = std::make_shared<float>(ParamIndexOptions{}.quality_weight);
  opts->add_to(cmd);
  cmd->add_option("--min-quality", *min_quality,
                  "the controllers' minimum sample quality, [0, 1] (default 0: every valid "
                  "sample)")
      ->check(number_in(0.0, 1.0));
  cmd->add_option("--quality-weight", *quality_weight,
                  "the controllers' pull toward the smaller IK error among the nearest samples, "
                  "0 to 100 "
                  "(default " + std::to_string(ParamIndexOptions{}.quality_weight).substr(0, 4) +
                      ")")
      ->check(number_in(0.0, 100.0));
  cmd->add_option("--markdown", *md, "write the results table (Markdown) here");
  cmd->add_option("--json", *json_out, "write every measure (JSON) here");
  cmd->add_option("--summary", *summary_md,
                  "write the Gait rows' summary at this min quality (a Markdown table row "
                  "under its header) here");
  cmd->add_option("--random", *randoms, "how many random click sequences")
      ->check(integer_in(0, 1000));
  cmd->add_option("--rate", *rate, "ticks per second of every walk and its measures (default 60)")
      ->check(number_in(10.0, 1000.0));
  cmd->callback([=] {
    if (const std::string e = opts->check(true); !e.empty()) {
      *exit_code = usage_error(e, "suite");
      return;
    }
    Outputs outputs;
    outputs.add_input(opts->file);
    Status declared = Status::Ok();
    if (!md->empty()) declared = outputs.add_file(*md, ".md", "--markdown");
    if (declared.ok() && !json_out->empty()) declared = outputs.add_file(*json_out, ".json", "--json");
    if (declared.ok() && !summary_md->empty())
      declared = outputs.add_file(*summary_md, ".md", "--summary");
    if (!declared.ok()) {
      *exit_code = fail(declared);
      return;
    }
    std::optional<Character> character;
    Result<std::shared_ptr<const MotionAsset>> asset = load_or_bake(*opts, *bopts, &character);
    if (!asset.ok()) {
      *exit_code = fail(asset.status());
      return;
    }
    ParamIndexOptions io;
    io.min_quality = *min_quality;
    io.quality_weight = *quality_weight;
    Result<std::shared_ptr<const ParamIndex>> index = ParamIndex::build(*asset, io);
    if (!index.ok()) {
      *exit_code = fail(index.status());
      return;
    }
    std::ostringstream table;
    table << "| scenario | method | arrived | final err (m) | skate (cm/s) | stance skate (cm/s) | "
             "contact skate (cm/s) | planted drift (mm) | path err mean/max (m) | "
             "time / expected (s) | pops (x source) | joint speed peak (x source) | pop ticks | "
             "standing motion (mm) | IK fail | collision ticks |\n"
          << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    nlohmann::ordered_json all = nlohmann::json::array();
    int failed = 0;
    SuiteSummary summary;
    for (const PathSpec& spec : standard_scenarios(*randoms)) {
      nlohmann::ordered_json row;
      row["scenario"] = spec.name;
      const std::pair<const char*, ControllerMode> methods[] = {
          {"Gait", ControllerMode::kGait},
          {"B0", ControllerMode::kPlaybackNoRepair},
          {"B1", ControllerMode::kDeformNoRepair}};
      for (const auto& [name, mode] : methods) {
        FollowOptions fo;
        fo.dt = 1.0f / *rate;
        fo.controller.mode = mode;
        Result<FollowResult> r = simulate_follow(*index, spec, fo);
        if (!r.ok()) {
          *exit_code = fail(r.status());
          return;
        }
        const FollowMeasures& m = r->measures;
        if (mode == ControllerMode::kGait) {
          if (!m.arrived) ++failed;
          summary.add(m);
        }
        table << "| " << spec.name << " | " << name << " | " << (m.arrived ? "yes" : "no")
              << " | " << fmt(m.final_error_m) << " | " << fmt(m.foot_skate_cm_s, 1) << " | "
              << fmt(m.foot_skate_stance_cm_s, 1) << " | " << fmt(m.foot_skate_contact_cm_s, 1)
              << " | " << fmt(m.planted_drift_mm, 2) << " | " << fmt(m.path_error_mean_m) << " / "
              << fmt(m.path_error_max_m) << " | " << fmt(m.time_s, 1) << " / "
              << fmt(m.expected_time_s, 1) << " | " << fmt(m.pop_ratio, 1) << " | "
              << fmt(m.joint_speed_peak_ratio, 2) << " | " << m.pop_ticks << " | "
              << fmt(m.standing_motion_mm, 2) << " | "
              << fmt(100.0f * m.ik_failure_fraction, 1) << " % | " << m.leg_collision_ticks
              << " |\n";
        row[name] = nlohmann::json::parse(follow_report_json(m, nullptr, nullptr, -1));
      }
      all.push_back(row);
    }
    std::ostringstream summary_row;
    summary_row << "| min quality | arrived | pops (x source) mean / max | pop ticks | "
                   "joint speed peak (x source) mean | contact skate (cm/s) | "
                   "stance skate (cm/s) | IK residual (mm) mean / max |\n"
                << "|---|---|---|---|---|---|---|---|\n"
                << "| " << fmt(*min_quality) << " | " << summary.scenarios - failed << " of "
                << summary.scenarios << " | " << fmt(summary.mean_pop()) << " / "
                << fmt(summary.pop_max) << " | " << summary.pop_ticks << " | "
                << fmt(summary.mean_joint_peak()) << " | " << fmt(summary.mean_contact_skate())
                << " | " << fmt(summary.mean_stance_skate()) << " | "
                << fmt(1000.0f * summary.mean_ik_residual(), 3) << " / "
                << fmt(1000.0f * summary.ik_residual_max, 3) << " |\n";
    Status st = Status::Ok();
    if (!md->empty()) st = outputs.stage(*md, table.str());
    if (st.ok() && !summary_md->empty()) st = outputs.stage(*summary_md, summary_row.str());
    if (st.ok() && !json_out->empty()) st = outputs.stage(*json_out, all.dump(2) + "\n");
    if (st.ok()) st = outputs.commit();
    if (!st.ok()) {
      *exit_code = fail(st);
      return;
    }
    std::cout << table.str();
    std::cout << failed << " Gait scenarios did not arrive\n";
    std::cout << "Gait at min quality " << fmt(*min_quality) << " over " << summary.scenarios
              << " scenarios: pops (x source) mean " << fmt(summary.mean_pop()) << ", max "
              << fmt(summary.pop_max) << "; pop ticks " << summary.pop_ticks
              << "; joint speed peak (x source) mean " << fmt(summary.mean_joint_peak())
              << "; stance skate (cm/s) mean "
              << fmt(summary.mean_stance_skate()) << "; contact skate (cm/s) mean "
              << fmt(summary.mean_contact_skate()) << "; IK residual (mm) mean "
              << fmt(1000.0f * summary.mean_ik_residual()) << ", max "
              << fmt(1000.0f * summary.ik_residual_max) << "\n";
  });
}

}  // namespace gait::cli
