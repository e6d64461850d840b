// uuv_mission_planner's report and goal-id base (I/O of the service, kept out of its main).
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "uuv/config/mission_config.hpp"
#include "uuv/service/runtime.hpp"
#include "uuv/stack/stack.hpp"

namespace uuv {

struct Args {
  std::string mission;
  double answer_timeout_s = 30.0, status_period_s = 0.5, arm_timeout_s = 30.0;
  std::uint32_t goal_id_base = 0;  ///< 0: derived from the clock
};

inline constexpr std::uint32_t kMaxLegs =
    10'000;  // goal ids of one mission: base .. base + legs - 1

/// Goal ids of a run: a clock-derived base, so a long-running generator never mistakes a
/// new run's goal for a re-delivery of an old one with the same id (it ignores those).
inline std::uint32_t default_goal_id_base() {
  const auto t = static_cast<std::uint64_t>(service::wall_ns() / 100'000'000) +
                 static_cast<std::uint64_t>(getpid());
  return 1 + static_cast<std::uint32_t>(t % 400'000) * kMaxLegs;
}

inline nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

inline void write_report(const service::Context& ctx, const Args& a,
                         const config::MissionSpec& spec, const std::vector<stack::LegReport>* reps,
                         std::uint32_t id_base, const std::string& outcome,
                         const std::string& failure,
                         const service::StateInput* state_guard = nullptr,
                         const service::SpeedMeter* speed = nullptr,
                         const service::SetpointInput* sp_guard = nullptr,
                         const service::CommandInput* cmd_guard = nullptr) {
  service::Report rep(ctx);
  if (state_guard != nullptr) state_guard->report(rep);
  if (sp_guard != nullptr) sp_guard->report(rep);
  if (cmd_guard != nullptr) cmd_guard->report(rep);
  if (speed != nullptr) speed->report(rep);
  rep["mission"] = spec.name;
  rep["file"] = spec.file.empty() ? a.mission : spec.file;
  rep["goal_id_base"] = id_base;
  rep["outcome"] = outcome;
  rep["failure"] = failure;
  auto& legs = rep["legs"] = nlohmann::json::array();
  for (std::size_t i = 0; i < spec.legs.size(); ++i) {
    const auto& l = spec.legs[i];
    const stack::LegReport r = reps ? (*reps)[i] : stack::LegReport{};
    legs.push_back({{"leg", i + 1},
                    {"goal_id", id_base + static_cast<std::uint32_t>(i)},
                    {"target_m", num(l.depth_m)},
                    {"mode", stack::to_string(l.mode)},
                    {"arrival_time_s",
                     l.mode == stack::GoalKind::TimedArrival ? num(l.arrival_time_s) : nullptr},
                    {"planned_s", num(r.planned_s)},
                    {"actual_s", num(r.actual_s)},
                    {"max_depth_err_m", num(r.max_depth_err_m)},
                    {"states", r.states},
                    {"err_samples", r.err_samples},
                    {"u_min_n", num(r.u_min_n)},
                    {"u_max_n", num(r.u_max_n)},
                    {"energy_j", num(r.energy_j)},
                    {"done", r.done}});
  }
  rep.write(ctx.report_file, *ctx.log);
}

}  // namespace uuv
