// uuv_trajectory_generator — goals in, plans (uuv/depth_plan) and goal status out.
//
//   uuv_trajectory_generator [common options] [--replan-threshold M] [--reference-start M]
//                            [--goal-delay S] [--dispatch listener|loop] [--report FILE]
//
// A thin shell over uuv::stack::TrajectoryGeneratorCore (protocol: docs/services.md):
//  - DepthGoal (command_state: reliable + transient local, so a restarted generator gets the
//    active goal): checked at once (a bad goal is REJECTED with the reason, the active plan
//    continues); an acceptable one is planned at the next state, from the reference if
//    within --reference-start of it, else from the state;
//  - VehicleState: plans a pending goal, replans when |z - z_d| > --replan-threshold,
//    reports REACHED. The generator is not on the per-period path: it publishes a plan only
//    when it decides one, and the controller evaluates it at every state;
//  - when a plan starts: realtime, a plan from the reference starts one period after the
//    state it was decided at (so the next state is answered with it), one from the state at
//    that state; lockstep, the first plan starts at its state (the loop waits there for it)
//    and every later one kDecisionLeadPeriods after its state, and the
//    generator republishes its plan with the watermark final_through_ns = latest state +
//    that lead every half lead, so the controller waits only when a decision for its state
//    could still come. A goal decided by the planner at state time t (its stamp) is decided
//    here at the state of t + --goal-delay (stack::GoalSchedule), so every lockstep run is
//    the same whatever the wall clock did; a goal arriving later is counted (late_goals);
//  - GoalStatus is stamped on the stack clock (realtime wall clock, lockstep state time);
//  - every state passes guard::StateGuard first: a rejected one is dropped (rejected_inputs
//    by reason, logged rate limited), so one bad state never replans or rejects the goal.
// --dispatch listener (default): goals and states are handled in their readers' DDS
// listeners (each takes only from its own reader; one mutex serialises the core); loop: in
// the main thread. The report (--report): service::Report + states, plans, goals, accepted,
// rejected, replans, reached, aborted, late_goals, deadline_missed_*.
#include "uuv/service/main.hpp"

#include <cmath>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "uuv/dds/convert.hpp"
#include "uuv/dds/publisher.hpp"
#include "uuv/dds/subscriber.hpp"
#include "uuv/service/runtime.hpp"

namespace uuv {
namespace {

struct Args {
  double replan_threshold_m = 0.25;
  double goal_delay_s = 1.0;
  double reference_start_m = 0.02;
};

/// Lockstep: how many periods after its state every decision starts. The controller answers
/// a state without waiting as long as the generator is at most this many states behind it.
constexpr int kDecisionLeadPeriods = 10;

class Generator : service::ServiceBase {
 public:
  Generator(service::Context& ctx, const Args& a)
      : ServiceBase(ctx),
        a_(a),
        plans_(part_),     // plan class
        statuses_(part_),  // command_state
        gen_(ctx.vehicle, options(ctx, a)),
        schedule_(ctx.lockstep() ? stack::from_s(a.goal_delay_s) : 0),
        state_in_(service::state_input(ctx)) {
    state_buf_.reserve(512);  // > the reader's max_samples: no reallocation
    meta_.reserve(512);
    sts_.reserve(8);
    plan_msg_ = dds::to_msg(stack::PlanMessage{}, me_);  // the key is set once
  }

  ~Generator() {
    // Detach the listeners before the members they use go.
    states_.reset();
    goals_.reset();
  }

  int run() {
    ctx_.log->info(
        "{} clock, {:g} Hz, replan threshold {:g} m, reference start {:g} m, max depth {:g} m",
        service::to_string(ctx_.clock), ctx_.rate_hz, a_.replan_threshold_m, a_.reference_start_m,
        ctx_.vehicle.max_depth_m);
    goals_.emplace(part_, service::vehicle_reader(ctx_),
                   service::on_data(dispatch_, wake_, [this] { on_goals(); }));
    states_.emplace(part_, service::monitor_endpoint(ctx_),
                    service::on_data(dispatch_, wake_, [this] { on_states(); }));
    report_.count_requested(*states_);
    // The handlers use goals_ / states_: both are built.
    goals_->listen();
    states_->listen();
    while (!service::stop_requested()) {
      if (wake_.wait(std::chrono::milliseconds(50))) {  // loop dispatch
        on_goals();
        on_states();
      }
    }
    std::lock_guard<std::mutex> lock(mu_);
    ctx_.log->info("stopping: {} states, {} plans, {} goals ({} rejected), {} replans", n_.states,
                   n_.plans, n_.goals, log_.rejected, log_.replans);
    write_report();
    return 0;
  }

 private:
  static stack::TrajectoryGeneratorCore::Options options(const service::Context& ctx,
                                                         const Args& a) {
    stack::TrajectoryGeneratorCore::Options o;
    o.replan_threshold_m = a.replan_threshold_m;
    o.reference_start_m = a.reference_start_m;
    if (ctx.lockstep()) {
      // The first decision: no watermark precedes it (the loop waits at its state), so it
      // starts at its own state, as uuv_design simulate does; publish_plan() then moves every
      // later decision the lead ahead.
      o.reference_start_delay_ns = 0;
      o.state_start_delay_ns = 0;
    } else {
      o.reference_start_delay_ns = ctx.period_ns;
      o.state_start_delay_ns = 0;
    }
    return o;
  }

  void on_goals() {  // listener: the goal reader's lock held
    std::lock_guard<std::mutex> lock(mu_);
    goal_buf_.clear();
    goals_->take_all(goal_buf_);
    for (const auto& m : goal_buf_) {
      ++n_.goals;
      const stack::Goal g = dds::from_msg(m);
      ctx_.log->debug("goal {} received: {:g} m {} (arrival {:g} s)", g.id, g.depth_m,
                      stack::to_string(g.kind), g.arrival_time_s);
      if (!schedule_.push(g, latest_))
        ctx_.log->error(
            "lockstep: goal {} (decided at t = {:.3f} s) arrived after t = {:.3f} s: it starts "
            "late, "
            "the run is not reproducible (planner starved?)",
            g.id, stack::to_s(g.stamp_ns), stack::to_s(g.stamp_ns + schedule_.delay()));
    }
    bool planned = false;
    while (auto g = schedule_.pop_immediate()) {
      to_core(*g);
      planned = true;
    }
    // Lockstep at state 0 (the loop waits for the first decision): plan at it now.
    if (planned && clock_.lockstep() && latest_ && last_.step_k == 0) on_state(last_);
  }

  void to_core(const stack::Goal& g) {
    auto out = gen_.on_goal(g, nullptr);  // an acceptable goal is planned at the next state
    publish_statuses(out, nullptr);
  }

  void on_states() {  // listener: the state reader's lock held
    std::lock_guard<std::mutex> lock(mu_);
    state_buf_.clear();
    meta_.clear();
    states_->take_all(state_buf_, meta_);
    for (std::size_t i = 0; i < state_buf_.size(); ++i) {
      const auto& m = state_buf_[i];
      ++n_.states;
      const stack::StateSample s = dds::from_msg(m);
      // Rejected: dropped before the core (an active goal is never replanned from it).
      // Repeat (the lockstep simulator republishes state 0 until it is answered): the core
      // sees it again, so a goal that arrived meanwhile is planned at it.
      const service::Input in = state_in_.check(s, meta_[i], clock_.now(), *ctx_.log);
      if (in == service::Input::kRejected) continue;
      clock_.on_state(s.stamp_ns);
      latest_ = s.stamp_ns;
      last_ = s;
      on_state(s);
      // Deadline misses as of the last state (the shutdown's misses do not count).
      report_.freeze_deadlines();
    }
  }

  void on_state(const stack::StateSample& s) {
    while (auto g = schedule_.pop_due(s.stamp_ns)) to_core(*g);
    sts_.clear();
    gen_.on_state(s, sts_);
    if (!sts_.empty()) publish_statuses(sts_, &s);
    publish_plan(s.stamp_ns);
  }

  /// Publishes the plan when it is a new decision; lockstep also when the watermark moved half
  /// a lead since the last sample (the lockstep loop waits for nothing before its first plan).
  void publish_plan(stack::Nanos state_ns) {
    const bool decided = gen_.plan_id() != published_plan_id_;
    stack::Nanos watermark = 0;
    if (clock_.lockstep()) {
      if (gen_.plan_id() == 0) return;
      watermark = gen_.decided_through(state_ns);
      const stack::Nanos half_lead = kDecisionLeadPeriods * ctx_.period_ns / 2;
      if (!decided && watermark < published_watermark_ + half_lead) return;
    } else if (!decided) {
      return;
    }
    stack::PlanMessage p = gen_.plan_message();
    p.stamp_ns = clock_.now();
    p.seq = ++plan_seq_;
    p.final_through_ns = watermark;
    dds::fill(plan_msg_, p);
    if (!plans_.write(plan_msg_)) service::write_failed(ctx_, "uuv/depth_plan");
    published_plan_id_ = gen_.plan_id();
    published_watermark_ = watermark;
    if (clock_.lockstep() && plan_seq_ == 1) {
      const stack::Nanos lead = kDecisionLeadPeriods * ctx_.period_ns;
      gen_.set_start_delays(lead, lead);
    }
    if (decided) ++n_.plans;
  }

  void publish_statuses(std::vector<stack::GoalStatusUpdate>& out, const stack::StateSample* s) {
    const double z = s != nullptr ? s->depth_m : NAN;
    for (auto& u : out) {
      u.stamp_ns = clock_.now();
      u.seq = ++status_seq_;
      statuses_.write(dds::to_msg(u, me_));
      const std::string line = log_.add(u, z);
      if (u.state == stack::GoalState::Rejected)
        ctx_.log->warn("{}", line);
      else if (!line.empty())
        ctx_.log->info("{}", line);
    }
  }

  void write_report() {
    service::Report& rep = report_;
    rep["states"] = n_.states;
    rep["plans"] = n_.plans;
    rep["plan_samples"] = plan_seq_;
    rep["goals"] = n_.goals;
    rep["accepted"] = log_.accepted;
    rep["rejected"] = log_.rejected;
    rep["replans"] = log_.replans;
    rep["reached"] = log_.reached;
    rep["aborted"] = log_.aborted;
    rep["late_goals"] = schedule_.late();
    state_in_.report(rep);
    rep.write(ctx_.report_file, *ctx_.log);
  }

  struct Counts {
    std::uint64_t states = 0;
    std::uint64_t plans = 0;
    std::uint64_t goals = 0;
  };
  const Args& a_;
  dds::Publisher<msg::DepthPlan> plans_;
  dds::Publisher<msg::GoalStatus> statuses_;
  stack::TrajectoryGeneratorCore gen_;
  stack::GoalSchedule schedule_;
  std::optional<stack::Nanos> latest_;  ///< the latest accepted state's stamp
  stack::StateSample last_;             ///< and that state
  service::StateInput state_in_;
  std::mutex mu_;  ///< the core and everything below
  Counts n_;
  stack::GoalStatusLog log_;
  std::uint64_t status_seq_ = 0;
  std::uint64_t plan_seq_ = 0;
  std::uint32_t published_plan_id_ = 0;
  stack::Nanos published_watermark_ = 0;
  std::vector<msg::DepthGoal> goal_buf_;
  std::vector<msg::VehicleState> state_buf_;
  std::vector<dds::SampleMeta> meta_;
  std::vector<stack::GoalStatusUpdate> sts_;
  msg::DepthPlan plan_msg_;
  // Declared last: destroyed (listeners detached) before everything they use.
  std::optional<dds::Subscriber<msg::DepthGoal>> goals_;
  std::optional<dds::Subscriber<msg::VehicleState>> states_;
};

}  // namespace
}  // namespace uuv

int main(int argc, char** argv) {
  uuv::Args a;
  return uuv::service::run_service<
      uuv::Generator>(argc, argv, "trajectory_generator", a, [&](CLI::App& app) {
    app.add_option("--replan-threshold", a.replan_threshold_m,
                   "replan from the state when |z - z_d| exceeds this [m]")
        ->check(CLI::PositiveNumber);
    app.add_option(
           "--reference-start", a.reference_start_m,
           "plan a goal from the reference (the active plan) when |z - z_d| <= this, else from the "
           "state; 0: always from the state [m]")
        ->check(CLI::Range(0.0, 10.0));
    app.add_option("--goal-delay", a.goal_delay_s,
                   "lockstep: a goal decided at state time t is decided here at t + this "
                   "(deterministic runs) [s]")
        ->check(CLI::Range(0.0, 60.0));
  });
}
