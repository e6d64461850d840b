// uuv_trajectory_generator — goals in, publish-ahead setpoints and goal status out.
//
//   uuv_trajectory_generator [common options] [--lead N] [--replan-threshold M]
//                            [--reference-start M] [--dispatch listener|loop] [--report FILE]
//
// A thin shell over uuv::stack::TrajectoryGeneratorCore (protocol: services/README.md, step 2):
//  - DepthGoal (command_state: reliable + transient local, so a restarted generator gets the
//    active goal): checked at once (a bad goal is REJECTED with the reason, the active plan
//    continues); an acceptable one is planned at the next state (lockstep state 0: at once),
//    from the reference if within --reference-start of it (realtime: `lead` periods later);
//  - VehicleState k: plans a pending goal, replans when |z - z_d| > --replan-threshold,
//    reports REACHED, and publishes the setpoints for t_{k+1} .. t_{k+lead} (and t_k when a
//    plan starts at state k); in realtime after a backlog only the newest state's setpoints
//    are published (every state still goes through the core in order);
//  - lockstep: a goal decided by the planner at state time t (its stamp) starts at the state
//    of t + --goal-delay (stack::GoalSchedule), so every run is the same whatever the wall
//    clock did; a goal arriving later than that is counted (late_goals) and logged;
//  - GoalStatus is stamped on the stack clock (realtime wall clock, lockstep state time);
//  - every state passes guard::StateGuard first: a rejected one is dropped (rejected_inputs
//    by reason, logged rate limited), so one bad state never replans or rejects the goal.
// --dispatch listener (default): goals and states are handled in their readers' DDS
// listeners (each takes only from its own reader; one mutex serialises the core); loop: in
// the main thread. The report (--report): service::Report + states, setpoints, goals,
// accepted, rejected, replans, reached, aborted, setpoints_superseded, deadline_missed_*.
#include <cmath>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "uuv/dds/convert.hpp"
#include "uuv/dds/publisher.hpp"
#include "uuv/dds/subscriber.hpp"
#include "uuv/service/main.hpp"
#include "uuv/service/runtime.hpp"

namespace uuv {
namespace {

struct Args {
  int lead = 0;  ///< 0: kLeadRealtime / kLeadLockstep
  double replan_threshold_m = 0.25, goal_delay_s = 1.0, reference_start_m = 0.02;
};

class Generator : service::ServiceBase {
 public:
  Generator(service::Context& ctx, const Args& a)
      : ServiceBase(ctx), a_(a),
        setpoints_(part_, service::periodic_endpoint(ctx, dds::Role::kWriter, true)),
        statuses_(part_),  // command_state
        gen_(ctx.vehicle, options(ctx, a)),
        schedule_(ctx.lockstep() ? stack::from_s(a.goal_delay_s) : 0),
        state_in_(service::state_input(ctx)) {
    state_buf_.reserve(512), meta_.reserve(512);  // > the reader's max_samples: no reallocation
    sps_.reserve(64), sts_.reserve(8);
    sp_msg_ = dds::to_msg(stack::SetpointSample{}, me_);  // the key is set once
  }

  ~Generator() {
    states_.reset();  // detach the listeners before the members they use go
    goals_.reset();
  }

  int run() {
    ctx_.log->info("{} clock, {:g} Hz, lead {} period(s), replan threshold {:g} m, max depth {:g} m",
                   service::to_string(ctx_.clock), ctx_.rate_hz, lead(ctx_, a_), a_.replan_threshold_m,
                   ctx_.vehicle.max_depth_m);
    goals_.emplace(part_, dds::EndpointOptions{},
                   service::on_data(dispatch_, wake_, [this] { on_goals(); }));
    states_.emplace(part_, service::periodic_endpoint(ctx_, dds::Role::kReader),
                    service::on_data(dispatch_, wake_, [this] { on_states(); }));
    goals_->listen(), states_->listen();  // the handlers use goals_ / states_: both are built
    while (!service::stop_requested()) {
      if (wake_.wait(std::chrono::milliseconds(50))) on_goals(), on_states();  // loop dispatch
    }
    std::lock_guard<std::mutex> lock(mu_);
    ctx_.log->info("stopping: {} states, {} setpoints, {} goals ({} rejected), {} replans", n_.states,
                   n_.setpoints, n_.goals, log_.rejected, log_.replans);
    write_report();
    return 0;
  }

 private:
  // Lockstep: a longer lead, so the controller finds setpoint k already there when state k
  // arrives even if the generator is a few states behind (it then never waits for one).
  static constexpr int kLeadRealtime = 2, kLeadLockstep = 6;
  static int lead(const service::Context& ctx, const Args& a) {
    return a.lead > 0 ? a.lead : (ctx.lockstep() ? kLeadLockstep : kLeadRealtime);
  }
  static stack::TrajectoryGeneratorCore::Options options(const service::Context& ctx, const Args& a) {
    stack::TrajectoryGeneratorCore::Options o;
    o.period_ns = ctx.period_ns;
    o.lead = lead(ctx, a);
    o.republish_window = !ctx.lockstep();  // lockstep: reliable KEEP_ALL, no setpoint is lost
    // A sample stays usable for 50 ms (5 periods at 100 Hz), and never less than 5 periods.
    o.valid_for_ns = std::max<stack::Nanos>(50'000'000, 5 * ctx.period_ns);
    o.replan_threshold_m = a.replan_threshold_m;
    o.reference_start_m = a.reference_start_m;
    o.reference_start_periods = ctx.lockstep() ? 0 : o.lead;  // the first setpoints ahead of their time
    return o;
  }

  void on_goals() {  // listener: the goal reader's lock held
    std::lock_guard<std::mutex> lock(mu_);
    goal_buf_.clear();
    goals_->take_all(goal_buf_);
    for (const auto& m : goal_buf_) {
      if (m.vehicle_id() != me_) continue;
      ++n_.goals;
      const stack::Goal g = dds::from_msg(m);
      ctx_.log->debug("goal {} received: {:g} m {} (arrival {:g} s)", g.id, g.depth_m,
                      stack::to_string(g.kind), g.arrival_time_s);
      if (!schedule_.push(g, latest_, clock_.lockstep() ? lead(ctx_, a_) * ctx_.period_ns : 0))
        ctx_.log->error("lockstep: goal {} (decided at t = {:.3f} s) arrived after t = {:.3f} s: it starts late, "
                        "the run is not reproducible (planner starved?)", g.id, stack::to_s(g.stamp_ns),
                        stack::to_s(g.stamp_ns + schedule_.delay()));
    }
    bool planned = false;
    while (auto g = schedule_.pop_immediate()) to_core(*g), planned = true;
    // Lockstep at state 0 (the loop waits for its answer): plan at it now, not at its repeat.
    if (planned && clock_.lockstep() && latest_ && last_.step_k == 0) on_state(last_, true);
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
    // Realtime with a backlog: every state goes through the core in order, but only the
    // newest one's setpoints are published (the older ones are for times already answered).
    const msg::VehicleState* newest = nullptr;
    for (const auto& m : state_buf_)
      if (m.vehicle_id() == me_) newest = &m;
    for (std::size_t i = 0; i < state_buf_.size(); ++i) {
      const auto& m = state_buf_[i];
      if (m.vehicle_id() != me_) continue;
      ++n_.states;
      const stack::StateSample s = dds::from_msg(m);
      // Rejected: dropped before the core (an active goal is never replanned from it).
      // Repeat (the lockstep simulator republishes state 0 until it is answered): the core
      // sees it again, so a goal that arrived meanwhile is planned at it.
      const service::Input in = state_in_.check(s, meta_[i], clock_.now(), *ctx_.log);
      if (in == service::Input::kRejected) continue;
      clock_.on_state(s.stamp_ns);
      latest_ = s.stamp_ns, last_ = s;
      // A repeat (state 0 until answered: e.g. the controller's reader matched late) gets the
      // whole window again, t_k included, as does a state at which a deferred goal became due.
      on_state(s, in == service::Input::kRepeat, clock_.lockstep() || &m == newest);
      // Deadline misses as of the last state (the shutdown's misses do not count).
      n_.missed_offered = setpoints_.offered_deadline_missed();
      n_.missed_requested = states_->requested_deadline_missed();
    }
  }

  void on_state(const stack::StateSample& s, bool due, bool publish = true) {
    while (auto g = schedule_.pop_due(s.stamp_ns)) to_core(*g), due = true;
    sps_.clear();
    sts_.clear();
    gen_.on_state(s, sps_, sts_, schedule_.next_due(), due);
    for (std::size_t i = 0; publish && i < sps_.size(); ++i) {
      dds::fill(sp_msg_, sps_[i]);
      if (!setpoints_.write(sp_msg_)) service::write_failed(ctx_, "uuv/depth_setpoint");
    }
    (publish ? n_.setpoints : n_.superseded) += sps_.size();
    if (!sts_.empty()) publish_statuses(sts_, &s);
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
    service::Report rep(ctx_);
    rep["states"] = n_.states;
    rep["setpoints"] = n_.setpoints;
    rep["goals"] = n_.goals;
    rep["accepted"] = log_.accepted;
    rep["rejected"] = log_.rejected;
    rep["replans"] = log_.replans;
    rep["reached"] = log_.reached;
    rep["aborted"] = log_.aborted;
    rep["setpoints_superseded"] = n_.superseded;
    rep["late_goals"] = schedule_.late();
    rep["deadline_missed_offered"] = n_.missed_offered;
    rep["deadline_missed_requested"] = n_.missed_requested;
    rep["deadline_missed_total_at_exit"] =
        setpoints_.offered_deadline_missed() + states_->requested_deadline_missed();
    rep.deadline_misses(n_.missed_offered + n_.missed_requested);
    state_in_.report(rep);
    rep.write(ctx_.report_file, *ctx_.log);
  }

  struct Counts {
    std::uint64_t states = 0, setpoints = 0, goals = 0, superseded = 0, missed_offered = 0, missed_requested = 0;
  };
  const Args& a_;
  dds::Publisher<msg::DepthSetpoint> setpoints_;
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
  std::vector<msg::DepthGoal> goal_buf_;
  std::vector<msg::VehicleState> state_buf_;
  std::vector<dds::SampleMeta> meta_;
  std::vector<stack::SetpointSample> sps_;
  std::vector<stack::GoalStatusUpdate> sts_;
  msg::DepthSetpoint sp_msg_;
  // Declared last: destroyed (listeners detached) before everything they use.
  std::optional<dds::Subscriber<msg::DepthGoal>> goals_;
  std::optional<dds::Subscriber<msg::VehicleState>> states_;
};

}  // namespace
}  // namespace uuv

int main(int argc, char** argv) {
  uuv::Args a;
  return uuv::service::run_service<uuv::Generator>(argc, argv, "trajectory_generator", a, [&](CLI::App& app) {
    app.add_option("--lead", a.lead, "setpoints published ahead per state [periods] (default 2, lockstep 6)")->check(CLI::Range(1, 20));
    app.add_option("--replan-threshold", a.replan_threshold_m,
                   "replan from the state when |z - z_d| exceeds this [m]")
        ->check(CLI::PositiveNumber);
    app.add_option("--reference-start", a.reference_start_m, "plan a goal from the reference (the active plan) "
                   "when |z - z_d| <= this, else from the state; 0: always from the state [m]")->check(CLI::Range(0.0, 10.0));
    app.add_option("--goal-delay", a.goal_delay_s,
                   "lockstep: a goal decided at state time t starts at t + this (deterministic runs) [s]")
        ->check(CLI::Range(0.0, 60.0));
  });
}
