#!/usr/bin/env python3
"""Trust-boundary acceptance test (ctest labels `dds;e2e`, domains 140-159).

The realtime stack (plant simulator, controller, trajectory generator, mission planner with a
two-leg mission) flies a descent while uuv_inject, a second writer with the vehicle's id,
interleaves NaN, +-inf, +-1e9, 1e308, -5000 m, out-of-envelope values, stale / future /
time-travelling stamps, replayed seqs and plausible-but-wrong depths into uuv/vehicle_state,
uuv/thrust_command, uuv/depth_setpoint (the controller's observation, read by the planner) and
uuv/depth_plan (corrupted copies of the real decision: non-finite or out-of-envelope arcs and
targets, decision times still to come). Asserted on DATA:
  - every thrust command of the real controller (seen by the injector's reader: samples of
    other writers) is finite and within thrust.limits,
  - every goal of the mission reaches REACHED (GoalStatus seen on the wire) and never
    REJECTED / ABORTED; the mission report has every leg done within its tolerance,
  - the generator neither replanned nor rejected a goal,
  - the services' reports count the rejections by reason (rejected_inputs).

  python3 e2e_inject.py CASE --bin BUILD/bin --repo REPO --domain N [--keep DIR]
                        [--inject-bin DIR] [--seed S]

--inject-bin: where uuv_inject is (default --bin), e.g. to fly the injector against the
services of another build (to show the test fails without the guard).
"""
import json
import math
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from e2e import Failure, Recording, Stack, check, mission, read_csv, run_cases  # noqa: E402

CASES = {}


def case(fn):
    CASES[fn.__name__] = fn
    return fn


TOPIC = {"state": "uuv/vehicle_state", "command": "uuv/thrust_command", "setpoint": "uuv/depth_setpoint",
         "plan": "uuv/depth_plan"}


def load(path, what):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise Failure(f"{what}: cannot read {path}: {e}")


def rejected(rep, topic):
    """rejected_inputs[topic] of a service report ({} when absent)."""
    return (rep.get("rejected_inputs") or {}).get(topic) or {}


def start_injector(s, args, tmp, report, topics, duration, rate, seed, kinds=None):
    inject_bin = args.inject_bin or args.bin
    cmd = [os.path.join(inject_bin, "uuv_inject"), "--domain", str(s.domain), "--vehicle-id", "e2e-1",
           "--vehicle", s.vehicle, "--profiles", s.profiles, "--seed", str(seed), "--rate", str(rate),
           "--duration", str(duration), "--topics", ",".join(topics), "--wait-real", "60",
           "--report", report] + (["--kinds", ",".join(kinds)] if kinds else [])
    log_path = os.path.join(tmp, "inject.log")
    log = open(log_path, "ab", buffering=0)
    p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                         start_new_session=True, env=dict(os.environ, FASTRTPS_DEFAULT_PROFILES_FILE=s.profiles))
    s.procs["inject"] = p
    s.logs["inject"] = log_path
    print(f"  started inject (pid {p.pid}): {' '.join(cmd[:1] + cmd[3:4] + cmd[9:])}")
    return p


@case
def inject_bad_inputs(args, tmp):
    """A hostile second writer on all three periodic inputs during a two-leg realtime mission."""
    s = Stack(args, tmp)
    seed = int(args.seed or 11)
    legs = [{"depth": 8.0, "mode": "time-optimal", "hold": 2.0, "tolerance": 0.05, "timeout": 60},
            {"depth": 3.0, "mode": "energy-saving", "hold": 2.0, "tolerance": 0.05, "timeout": 60}]
    m = mission(tmp, legs)
    rep_path = {n: os.path.join(tmp, n + ".json") for n in
                ("mission_planner", "trajectory_generator", "controller", "plant_simulator", "inject")}
    sim_csv = os.path.join(tmp, "sim.csv")
    try:
        s.start("plant_simulator", "uuv_plant_simulator",
                ["--trace", sim_csv, "--report", rep_path["plant_simulator"]])
        # Strength 100 as in the launch files: uuv/thrust_command is EXCLUSIVE, so the injector's
        # commands (strength 0) never reach the simulator while the controller is on time.
        s.start("controller", "uuv_controller", ["--report", rep_path["controller"], "--ownership-strength", "100"])
        s.start("trajectory_generator", "uuv_trajectory_generator", ["--report", rep_path["trajectory_generator"]])
        s.start("mission_planner", "uuv_mission_planner", ["--mission", m, "--report", rep_path["mission_planner"]])
        # The injector waits for the real stream of each topic, then injects until stopped.
        start_injector(s, args, tmp, rep_path["inject"], ["state", "command", "setpoint", "plan"], 300, 20, seed)
        rc = s.wait("mission_planner", 240)
        s.kill("inject", signal.SIGTERM)  # writes its report
        check(rc == 0, f"mission completed (exit {rc})\n{s.tail('mission_planner')}")
    finally:
        s.stop_all()
    inj = load(rep_path["inject"], "injector report")
    sent = inj["sent"]
    for t in ("state", "command", "setpoint", "plan"):
        print(f"  injected on {TOPIC[t]}: {json.dumps(sent.get(t, {}), sort_keys=True)}")
        check(sent.get(t, {}).get("total", 0) >= 50, f"injector sent {sent.get(t, {}).get('total', 0)} samples on {TOPIC[t]}")
    # 1. Every command of the real controller finite and within the thrust limits.
    cmd = inj["observed"]["thrust_command"]
    print(f"  real thrust commands: {json.dumps(cmd)}")
    check(cmd["count"] >= 500, f"{cmd['count']} real thrust commands observed")
    check(cmd["non_finite"] == 0, f"{cmd['non_finite']} non-finite real commands (0 expected)")
    check(cmd["out_of_limits"] == 0,
          f"{cmd['out_of_limits']} real commands outside [{cmd['limit_low_n']}, {cmd['limit_high_n']}] N "
          f"(range {cmd['min_n']} .. {cmd['max_n']} N)")
    # 2. Every goal REACHED, none rejected or aborted (GoalStatus on the wire), legs done.
    mp = load(rep_path["mission_planner"], "mission planner report")
    statuses = inj["observed"]["goal_status"]
    for leg in mp["legs"]:
        gid = str(leg["goal_id"])
        seen = sorted(statuses.get(gid, []))
        print(f"  leg {leg['leg']}: {json.dumps(leg)}; GoalStatus states seen: {seen}")
        check("reached" in seen, f"goal {gid} ({leg['target_m']} m) REACHED on the wire")
        check("rejected" not in seen and "aborted" not in seen, f"goal {gid} never rejected or aborted")
        check(leg["done"], f"leg {leg['leg']} done")
        check(leg["max_depth_err_m"] is not None and leg["max_depth_err_m"] <= 0.25,
              f"leg {leg['leg']} max |z - z_d| {leg['max_depth_err_m']} m <= 0.25 m (the replan threshold)")
        for k in ("u_min_n", "u_max_n"):
            u = leg[k]
            check(u is not None and math.isfinite(u) and cmd["limit_low_n"] <= u <= cmd["limit_high_n"],
                  f"leg {leg['leg']} {k} = {u} N within the limits (the planner's command input)")
    rows = read_csv(sim_csv)
    z_end = float(rows[-1]["z"])
    check(abs(z_end - legs[-1]["depth"]) <= legs[-1]["tolerance"],
          f"the simulated vehicle ended at {z_end:.3f} m (goal {legs[-1]['depth']} m +- {legs[-1]['tolerance']} m)")
    zs = [float(r["z"]) for r in rows]
    check(all(math.isfinite(z) for z in zs) and max(zs) <= 8.0 + 0.25,
          f"simulated depth stayed finite, deepest {max(zs):.3f} m (<= 8.25 m)")
    # 3. The generator neither replanned nor rejected a goal.
    gen = load(rep_path["trajectory_generator"], "generator report")
    print(f"  generator: replans {gen.get('replans')}, rejected goals {gen.get('rejected')}, "
          f"rejected_inputs {json.dumps(gen.get('rejected_inputs'))}")
    check(gen.get("replans") == 0, f"generator replanned {gen.get('replans')} times (0 expected)")
    check(gen.get("rejected") == 0, f"generator rejected {gen.get('rejected')} goals (0 expected)")
    # 4. Rejections counted by reason at every receiving service.
    ctl = load(rep_path["controller"], "controller report")
    sim = load(rep_path["plant_simulator"], "simulator report")
    expect = [
        ("trajectory_generator", gen, "state", ("non_finite", "envelope", "sequence", "stale", "future", "innovation")),
        ("controller", ctl, "state", ("non_finite", "envelope", "sequence", "stale", "future", "innovation")),
        ("mission_planner", mp, "setpoint", ("non_finite", "envelope", "sequence", "stale", "future")),
        ("controller", ctl, "plan", ("malformed", "envelope", "future")),
    ]
    # uuv/thrust_command is EXCLUSIVE: the weaker injector is ignored by DDS before the
    # simulator's command guard (which tests/guard covers reason by reason). Only the owner's
    # commands may reach the simulator; the injector's may only while the owner misses its
    # deadline, so at most a few owner switches per deadline miss.
    cbw = sim.get("commands_by_writer") or {}
    print(f"  plant_simulator commands_by_writer: {json.dumps(cbw, sort_keys=True)}")
    misses = ctl.get("deadline_misses") or 0
    check(cbw.get("switches", 0) <= 2 * (misses + 1),
          f"plant_simulator: {cbw.get('switches')} owner switches <= 2 x ({misses} controller deadline misses + 1)")
    for name, rep, t, reasons in expect:
        got = rejected(rep, TOPIC[t])
        print(f"  {name} rejected_inputs[{TOPIC[t]}]: {json.dumps(got, sort_keys=True)}")
        for r in reasons:
            check(got.get(r, 0) > 0, f"{name} counted '{r}' rejections on {TOPIC[t]} ({got.get(r, 0)})")
        total = sum(v for v in got.values() if isinstance(v, (int, float)))
        bad = sent[t]["total"] - sent[t].get("echo", 0)  # echoes are valid copies, accepted
        check(total <= bad, f"{name}: {total} rejections <= {bad} bad samples injected on {TOPIC[t]} "
                            "(no real sample rejected)")


@case
def inject_sensor_restart(args, tmp):
    """The simulator (the vehicle's only state source) is killed mid-descent and restarted at
    the surface while the injector sends nothing but bad states: the controller treats the
    all-rejected stream as lost (failsafe-no-state commands on the wire), the restarted source
    (new writer, seq from 1, a 'jump' of metres) is re-acquired once the track is stale, and
    the goal is REACHED."""
    s = Stack(args, tmp)
    seed = int(args.seed or 12)
    legs = [{"depth": 10.0, "mode": "time-optimal", "hold": 2.0, "tolerance": 0.05, "timeout": 90}]
    m = mission(tmp, legs)
    rep = {n: os.path.join(tmp, n + ".json") for n in ("mission_planner", "controller", "inject")}
    bad_only = ["nan", "inf", "ninf", "big", "huge", "deep", "over", "stale", "future"]
    try:
        rec = Recording(s, topics=["uuv/vehicle_state"]).start()
        s.start("plant_simulator", "uuv_plant_simulator", ["--trace", os.path.join(tmp, "sim1.csv")])
        s.start("controller", "uuv_controller", ["--report", rep["controller"]])
        s.start("trajectory_generator", "uuv_trajectory_generator")
        s.start("mission_planner", "uuv_mission_planner", ["--mission", m, "--report", rep["mission_planner"]])
        start_injector(s, args, tmp, rep["inject"], ["state"], 300, 50, seed, bad_only)
        # Mid-descent: a recorded state in the vehicle's plausible range (the injected bad
        # states are NaN/inf/huge/negative/over the envelope and never pass this filter) at
        # >= 4 m (the assertions below are on data; this only picks the moment).
        def real_depth(rows):
            zs = [float(r["depth_m"]) for r in rows if r.get("depth_m") not in (None, "")]
            zs = [z for z in zs if math.isfinite(z) and 0.0 <= z <= 50.0]
            return max(zs) if zs else 0.0
        rows = rec.wait_rows("uuv/vehicle_state", lambda rs: real_depth(rs) >= 4.0, 60, "vehicle mid-descent (>= 4 m)")
        print(f"  killing the simulator at z = {real_depth(rows):.2f} m (recorded)")
        s.kill("plant_simulator")
        time.sleep(1.5)  # > max_age: the track is stale; only bad states meanwhile
        s.start("plant_simulator", "uuv_plant_simulator", ["--trace", os.path.join(tmp, "sim2.csv")])
        rc = s.wait("mission_planner", 180)
        s.kill("inject", signal.SIGTERM)
        check(rc == 0, f"mission completed after the source restart (exit {rc})\n{s.tail('mission_planner')}")
    finally:
        s.stop_all()
    inj = load(rep["inject"], "injector report")
    print(f"  injected on {TOPIC['state']}: {json.dumps(inj['sent'].get('state', {}), sort_keys=True)}")
    cmd = inj["observed"]["thrust_command"]
    print(f"  real thrust commands: {json.dumps(cmd)}")
    check(cmd["non_finite"] == 0 and cmd["out_of_limits"] == 0, "every real command finite and within the limits")
    check(cmd.get("modes", {}).get("failsafe-no-state", 0) > 0,
          "controller commanded failsafe-no-state while only rejected states arrived")
    gid = str(load(rep["mission_planner"], "mission planner report")["legs"][0]["goal_id"])
    seen = sorted(inj["observed"]["goal_status"].get(gid, []))
    check("reached" in seen, f"goal {gid} REACHED on the wire after the restart (states seen: {seen})")
    rows = read_csv(os.path.join(tmp, "sim2.csv"))
    z_end = float(rows[-1]["z"])
    check(abs(z_end - 10.0) <= 0.05, f"restarted simulator's vehicle ended at {z_end:.3f} m (10 m +- 0.05)")
    got = rejected(load(rep["controller"], "controller report"), TOPIC["state"])
    print(f"  controller rejected_inputs[{TOPIC['state']}]: {json.dumps(got, sort_keys=True)}")
    for r in ("non_finite", "envelope", "stale", "future"):
        check(got.get(r, 0) > 0, f"controller counted '{r}' rejections ({got.get(r, 0)})")


if __name__ == "__main__":
    sys.exit(run_cases(CASES, "uuv-e2e-inject", [("--inject-bin", "directory of uuv_inject (default: --bin)"),
                                                  ("--seed", "injector seed (default 11)")]))
