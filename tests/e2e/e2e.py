#!/usr/bin/env python3
"""End-to-end tests of the distributed stack (ctest label `dds`).

Each case starts the services as separate processes on its own DDS domain and checks what
they did on DATA: the DDS samples themselves (a recording of the run started by the test,
`Recording`: uuv_bag record, read back per topic with uuv_bag export), the simulator's
--trace and the driver's --output CSV, and the JSON reports. Log text is only printed for
diagnosis (and used to wait until a program is ready), never asserted on. Every process a
case starts is cleaned up (process groups, SIGTERM then SIGKILL).

  python3 e2e.py CASE --bin BUILD/bin --repo REPO --domain N [--keep DIR]

Other e2e scripts import Stack, Recording, run_cases, check, case, Failure, mission,
read_csv from here.
"""
import argparse
import csv
import json
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

CASES = {}


def case(fn):
    CASES[fn.__name__] = fn
    return fn


class Failure(Exception):
    pass


class Skip(Exception):
    """The case could not judge what it checks here (the reason says why): exit 77, which
    ctest reports as skipped (SKIP_RETURN_CODE 77), never as passed."""


def check(cond, msg):
    if not cond:
        raise Failure(msg)
    print("  ok:", msg)


def bench_arming(exe, extra):
    """The arguments of `exe` with the test bench's arming: the simulated thrusters arm like
    the driver's, only with --arm, and a case that does not choose its own arming gets them
    armed at once (--arm --arm-delay 0), as the simulated vehicle of a test bench."""
    extra = list(extra)
    if os.path.basename(exe) == "uuv_plant_simulator" and "--arm" not in extra:
        return ["--arm", "--arm-delay", "0"] + extra
    return extra


class Stack:
    """Starts services, remembers them, and kills them all at the end."""

    def __init__(self, args, tmp, rate=100, clock="realtime", deadline_periods=5.0):
        self.bin, self.repo, self.domain, self.tmp = args.bin, args.repo, args.domain, tmp
        self.rate, self.clock, self.deadline_periods = rate, clock, deadline_periods
        self.vehicle = os.path.join(self.repo, "configs/vehicles/seamor.yaml")
        self.profiles = os.environ.get("UUV_E2E_PROFILES") or os.path.join(self.repo, "configs/dds/profiles.xml")
        self.procs = {}
        self.logs = {}

    def common(self, vehicle_id="e2e-1"):
        return ["--domain", str(self.domain), "--vehicle-id", vehicle_id, "--vehicle", self.vehicle,
                "--profiles", self.profiles, "--clock", self.clock, "--rate", str(self.rate),
                "--deadline-periods", str(self.deadline_periods)]

    def popen(self, name, cmd, nice=0):
        """Starts `cmd` (a full command line) as `name`, in its own process group, output to
        <tmp>/<name>.log; stopped by stop_all()."""
        log_path = os.path.join(self.tmp, name + ".log")
        log = open(log_path, "ab", buffering=0)
        env = dict(os.environ, FASTRTPS_DEFAULT_PROFILES_FILE=self.profiles)
        p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                             start_new_session=True, env=env,
                             preexec_fn=(lambda: os.nice(nice)) if nice else None)
        self.procs[name] = p
        self.logs[name] = log_path
        return p

    def start(self, name, exe, extra=(), vehicle_id="e2e-1", rt_priority=0):
        extra = bench_arming(exe, extra)
        cmd = [os.path.join(self.bin, exe)] + self.common(vehicle_id) + extra
        if rt_priority:  # SCHED_FIFO as on the vehicle; without the right a warning, normal scheduling
            cmd += ["--rt-priority", str(rt_priority)]
        p = self.popen(name, cmd)
        print(f"  started {name} (pid {p.pid}): {' '.join(cmd[:1] + list(extra))}")
        return p

    def kill(self, name, sig=signal.SIGKILL):
        p = self.procs[name]
        try:
            os.killpg(p.pid, sig)
        except ProcessLookupError:
            pass
        p.wait(timeout=30)
        return time.time_ns()

    def wait(self, name, timeout):
        try:
            return self.procs[name].wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            raise Failure(f"{name} did not finish within {timeout} s\n{self.tail(name)}")

    def log(self, name):
        with open(self.logs[name], errors="replace") as f:
            return f.read()

    def tail(self, name, n=25):
        return "\n".join(f"    [{name}] {l}" for l in self.log(name).splitlines()[-n:])

    def wait_for_log(self, name, text, timeout):
        end = time.time() + timeout
        while time.time() < end:
            if text in self.log(name):
                return True
            if self.procs[name].poll() is not None:
                break
            time.sleep(0.05)
        raise Failure(f"'{text}' not seen in {name}'s output within {timeout} s\n{self.tail(name)}")

    CRASH_SIGNALS = (signal.SIGSEGV, signal.SIGABRT, signal.SIGBUS, signal.SIGFPE, signal.SIGILL)

    def stop_all(self):
        """Stops every process still running. A process that crashed, before or at its stop
        (a crash signal; the tests' own kills use SIGKILL / SIGTERM / SIGINT), fails the test,
        or, when the test already fails, is printed beside its failure (a crashed service
        otherwise shows only as its peers' lease expiring)."""
        for name, p in self.procs.items():
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGTERM)
                except ProcessLookupError:
                    pass
        end = time.time() + 10
        for name, p in self.procs.items():
            try:
                p.wait(timeout=max(0.1, end - time.time()))
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        # A crash before the stop leaves the same exit status as one at it: one look after.
        crashed = [(name, -p.returncode) for name, p in self.procs.items() if -p.returncode in self.CRASH_SIGNALS]
        if crashed:
            what = "\n".join(f"{name} died by {signal.Signals(sig).name} during the test\n{self.tail(name)}"
                             for name, sig in crashed)
            if sys.exc_info()[0] is None:
                raise Failure(what)
            print("  also:", what)


class Recording:
    """`uuv_bag record -o <tmp>/<name>.mcap` of this run, started by the test (start()), and
    its samples read back as rows: rows(topic) is `uuv_bag export FILE --topic T --csv`,
    one dict per sample (the message fields by name, enums as enumerator names, plus
    log_time_ns = reception at the recorder and publish_time_ns = the DDS source time
    stamp, both wall clock ns). rows() works while the recorder still runs: the reader
    scans the file up to its last complete chunk, and chunks close every `chunk_s`.

        rec = Recording(s, topics=["uuv/thrust_command"]).start()
        ... run ...
        rows = rec.wait_rows("uuv/thrust_command", lambda rs: any(r["mode"] == "TRACKING" for r in rs),
                             30, "the controller tracks")
        rec.stop()

    `options`: the recorder's DDS options (default: the stack's common options, i.e. this
    domain and vehicle id; pass ["--domain", str(d), "--profiles", p] for every vehicle).
    """

    def __init__(self, stack, name="recorder", topics=(), chunk_s=0.2, options=None, extra=()):
        self.s, self.name, self.topics, self.chunk_s = stack, name, list(topics), chunk_s
        self.path = os.path.join(stack.tmp, name + ".mcap")
        self.options = list(options) if options is not None else stack.common()
        self.extra = list(extra)
        self.exports = 0

    def command(self):
        cmd = [os.path.join(self.s.bin, "uuv_bag"), "record", "-o", self.path, "--chunk-duration",
               str(self.chunk_s)] + self.options + self.extra
        if self.topics:
            cmd += ["--topics"] + self.topics
        return cmd

    def start(self, timeout=30):
        """Starts the recorder and waits until its readers exist (its 'recording' line)."""
        p = self.s.popen(self.name, self.command())
        print(f"  started {self.name} (pid {p.pid}): uuv_bag record -o {self.path} "
              f"{' '.join(self.topics) or '(every topic)'}")
        self.s.wait_for_log(self.name, "recording", timeout)
        return self

    def wait_matched(self, topics, timeout=30):
        """Waits until the recorder has matched a writer on each of `topics` (before samples
        that are published once, e.g. a goal's status, must be in the recording)."""
        for t in topics:
            self.s.wait_for_log(self.name, f"{t}: 1 writer(s) matched", timeout)

    def stop(self, sig=signal.SIGTERM, timeout=60):
        """Stops the recorder (it closes the file, indexed); returns its exit code."""
        p = self.s.procs[self.name]
        if p.poll() is None:
            os.killpg(p.pid, sig)
        return p.wait(timeout=timeout)

    def rows(self, topic):
        """Every recorded sample of `topic` so far, in reception order, as dicts."""
        self.exports += 1
        out = os.path.join(self.s.tmp, f"{self.name}_{topic.replace('/', '_')}.csv")
        r = subprocess.run([os.path.join(self.s.bin, "uuv_bag"), "export", self.path, "--topic", topic,
                            "--csv", out], capture_output=True, text=True, timeout=120)
        if r.returncode != 0:
            running = self.name in self.s.procs and self.s.procs[self.name].poll() is None
            if running and r.returncode == 2:
                return []  # no complete chunk with this topic's channel yet
            raise Failure(f"uuv_bag export {self.path} --topic {topic}: exit {r.returncode}: {r.stderr.strip()}")
        return read_csv(out)

    def wait_rows(self, topic, pred, timeout, what, period=0.2):
        """Polls rows(topic) until pred(rows) is true; returns the rows. Failure (naming
        `what`) after `timeout` s or when the recorder died."""
        end = time.time() + timeout
        while True:
            rows = self.rows(topic)
            if pred(rows):
                return rows
            if self.s.procs[self.name].poll() is not None:
                raise Failure(f"{what}: the recorder ended (exit {self.s.procs[self.name].returncode})\n"
                              f"{self.s.tail(self.name)}")
            if time.time() > end:
                raise Failure(f"{what}: not in the recording of {topic} within {timeout} s "
                              f"({len(rows)} samples)")
            time.sleep(period)


def after(rows, t_ns, key="log_time_ns"):
    """The rows received after wall time t_ns."""
    return [r for r in rows if int(r[key]) > t_ns]


def deepest(rows):
    """Largest depth_m of VehicleState rows (None if there are none)."""
    return max((float(r["depth_m"]) for r in rows), default=None)


def write(tmp, name, text):
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def mission(tmp, legs, name="mission.yaml"):
    lines = ["name: e2e", "legs:"]
    for l in legs:
        lines.append("  - {" + ", ".join(f"{k}: {v}" for k, v in l.items()) + "}")
    return write(tmp, name, "\n".join(lines) + "\n")


# ---------------------------------------------------------------------------------------


@case
def lockstep_equals_design(args, tmp):
    """A lockstep run of Simulation 3 (8 m TOT, 20 % uncertainty) equals uuv_design simulate."""
    s = Stack(args, tmp, rate=100, clock="lockstep")
    duration = 12.0
    m = mission(tmp, [{"depth": 8.0, "mode": "time-optimal", "hold": 1.0}])
    trace = os.path.join(tmp, "sim.csv")
    try:
        s.start("trajectory_generator", "uuv_trajectory_generator")
        s.start("controller", "uuv_controller")
        # --arm-timeout 0: the goal at t = 0 like the design run (the simulator is armed at once)
        s.start("mission_planner", "uuv_mission_planner", ["--mission", m, "--arm-timeout", "0"])
        s.start("plant_simulator", "uuv_plant_simulator",
                ["--uncertainty", "0.2", "--duration", str(duration), "--trace", trace])
        rc = s.wait("plant_simulator", 240)
        check(rc == 0, f"lockstep simulator finished its {duration} s (exit {rc})")
    finally:
        s.stop_all()
    ref_csv = os.path.join(tmp, "design.csv")
    subprocess.run([os.path.join(args.bin, "uuv_design"), "simulate", "--vehicle", s.vehicle,
                    "--depth", "8", "--uncertainty", "0.2", "--dt", "0.01", "--duration",
                    str(duration), "--csv", ref_csv], check=True, stdout=subprocess.DEVNULL)
    ref = read_csv(ref_csv)
    got = read_csv(trace)
    check(len(got) >= len(ref) - 1, f"trace has {len(got)} steps for {len(ref)} reference samples")
    worst = 0.0
    for r, g in zip(ref, got):
        for a, b in (("z", "z"), ("v", "v"), ("u", "u")):
            worst = max(worst, abs(float(r[a]) - float(g[b])))
    print(f"  max |difference| over z, v, u: {worst:.3e}")
    check(worst <= 1e-9, "every sample equals uuv_design simulate to 1e-9")


def run_mission_realtime(args, tmp, legs, report_name="mission.json", extra_sim=()):
    s = Stack(args, tmp)
    m = mission(tmp, legs)
    report = os.path.join(tmp, report_name)
    try:
        s.start("plant_simulator", "uuv_plant_simulator",
                ["--arm", "--arm-delay", "0.2", "--trace", os.path.join(tmp, "sim.csv")] + list(extra_sim))
        s.start("controller", "uuv_controller")
        s.start("trajectory_generator", "uuv_trajectory_generator")
        s.start("mission_planner", "uuv_mission_planner", ["--mission", m, "--report", report])
        rc = s.wait("mission_planner", 180)
        check(rc == 0, f"mission completed (exit {rc})\n{s.tail('mission_planner')}")
    finally:
        s.stop_all()
    with open(report) as f:
        return json.load(f)


@case
def demo_mission_realtime(args, tmp):
    """The demo mission in real time: every leg within 5 cm, arrival within 10 % of plan.

    The error is over every state of a leg's plan (the planner compares each with the
    setpoint for its stamp). It is a claim about the stack when it gets the CPU in time: on
    the vehicle the services run SCHED_FIFO (--rt-priority, configs/launch/vehicle.yaml), and
    so they do here when the test may (root / CAP_SYS_NICE; else each service warns and the
    bound can fail on a machine whose cores are busy: measured 39-64 mm at load 7 with
    normal scheduling, 0.8-4.2 mm with SCHED_FIFO at load 9).

    The first state of every plan is answered with that plan: the reference the controller
    tracked at the first state stamped at or after a plan's start (uuv/depth_setpoint, the
    controller's observation) belongs to that plan's goal (no period lost at a plan start)."""
    launch = os.path.join(args.repo, "configs/missions/demo.yaml")
    s = Stack(args, tmp)
    report = os.path.join(tmp, "mission.json")
    rt = 20
    rec = Recording(s, topics=["uuv/goal_status", "uuv/depth_setpoint"])
    try:
        rec.start()
        s.start("plant_simulator", "uuv_plant_simulator", rt_priority=rt)
        s.start("controller", "uuv_controller", rt_priority=rt)
        s.start("trajectory_generator", "uuv_trajectory_generator", rt_priority=rt)
        s.start("mission_planner", "uuv_mission_planner", ["--mission", launch, "--report", report], rt_priority=rt)
        rc = s.wait("mission_planner", 180)
        check(rc == 0, f"demo mission completed (exit {rc})\n{s.tail('mission_planner')}")
        rec.stop()
    finally:
        s.stop_all()
    # Every plan start (new goal or replan) as its statuses state it: ACCEPTED and ACTIVE both
    # carry it, and the status writer keeps only its newest sample, so a recorder can miss
    # the ACCEPTED that ACTIVE follows at once.
    starts = sorted({(int(round(float(r["plan_start_s"]) * 1e9)), int(r["goal_id"]))
                     for r in rec.rows("uuv/goal_status") if r["state"] in ("ACCEPTED", "ACTIVE")})
    sps = sorted((int(r["stamp_ns"]), int(r["goal_id"])) for r in rec.rows("uuv/depth_setpoint"))
    lost = []
    for start_ns, goal in starts:
        first = next(((t, g) for t, g in sps if t >= start_ns - 1000), None)
        if first is None or first[1] != goal:
            lost.append((goal, start_ns, first))
    print(f"  plan starts: {len(starts)}, answered with another plan at their first state: {len(lost)} {lost}")
    check(len(starts) >= 4, f"{len(starts)} plan starts recorded (the demo mission's 4 legs at least)")
    check(not lost, f"the first state of every plan answered with that plan ({len(lost)} periods lost)")
    with open(report) as f:
        rep = json.load(f)
    for i, leg in enumerate(rep["legs"]):
        print(f"  leg {i + 1}: {json.dumps(leg)}")
        check(leg["done"], f"leg {i + 1} done")
        check(leg["max_depth_err_m"] <= 0.05, f"leg {i + 1} max depth error {leg['max_depth_err_m'] * 1e3:.1f} mm <= 50 mm")
        # the max error is over the states compared with their setpoint: most of them, not none
        check(leg["err_samples"] >= 0.8 * leg["states"] > 0,
              f"leg {i + 1}: {leg['err_samples']} of {leg['states']} states compared with their setpoint")
        rel = abs(leg["actual_s"] - leg["planned_s"]) / leg["planned_s"]
        check(rel <= 0.10, f"leg {i + 1} arrival {leg['actual_s']:.2f} s vs plan {leg['planned_s']:.2f} s ({rel * 100:.1f} %)")


def truthy(v):
    return str(v).strip().lower() in ("1", "true", "yes")


def first_after(rows, t_ns, pred):
    for r in rows:
        if int(r["t_ns"]) > t_ns and pred(r):
            return int(r["t_ns"])
    return None


@case
def kill_controller(args, tmp):
    """kill -9 of the controller mid-descent: neutral thrust within two deadline periods at the
    driver, the vehicle floats up; after a restart the mission completes."""
    s = Stack(args, tmp)
    deadline_ns = int(s.deadline_periods * 1e9 / s.rate)
    m = mission(tmp, [{"depth": 12.0, "mode": "time-optimal", "hold": 1.0, "timeout": 60}])
    rec = Recording(s, topics=["uuv/vehicle_state", "uuv/thruster_status"])
    try:
        rec.start()
        s.start("plant_simulator", "uuv_plant_simulator", ["--arm", "--arm-delay", "0.2", "--trace", os.path.join(tmp, "sim.csv")])
        s.start("controller", "uuv_controller")
        s.start("trajectory_generator", "uuv_trajectory_generator")
        s.start("mission_planner", "uuv_mission_planner", ["--mission", m])
        states = rec.wait_rows("uuv/vehicle_state", lambda rs: (deepest(rs) or 0) >= 4.0, 60,
                               "vehicle mid-descent (>= 4 m)")
        check(deepest(states) >= 4.0, f"vehicle is mid-descent (recorded state at {deepest(states):.2f} m >= 4 m)")
        t_kill = s.kill("controller")
        time.sleep(2.0)
        s.start("controller", "uuv_controller")
        rc = s.wait("mission_planner", 120)
        check(rc == 0, f"mission completed after the controller restart (exit {rc})\n{s.tail('mission_planner')}")
        rec.stop()
    finally:
        s.stop_all()
    # The thrusters' own word (uuv/thruster_status, published at once on a change of neutral,
    # stamped with the wall clock like t_kill).
    rows = [dict(r, t_ns=r["stamp_ns"]) for r in rec.rows("uuv/thruster_status")]
    t_neutral = first_after(rows, t_kill, lambda r: truthy(r["neutral"]))
    check(t_neutral is not None, "the thrusters went neutral after the kill")
    dt = (t_neutral - t_kill) / 1e6
    check(t_neutral - t_kill <= 2 * deadline_ns,
          f"thrusters neutral {dt:.1f} ms after kill -9 (two deadline periods = {2 * deadline_ns / 1e6:.0f} ms)")
    t_back = first_after(rows, t_neutral, lambda r: not truthy(r["neutral"]))
    check(t_back is not None, "the thrusters resumed after the restart")


@case
def kill_generator(args, tmp):
    """kill -9 of the generator mid-descent: the controller notices it by the plan writer's
    liveliness (1 s lease) and goes HOLD: it flies the active plan to its end and holds its end
    depth (12 m); after a restart the generator picks up the active goal and the mission
    completes."""
    s = Stack(args, tmp)
    m = mission(tmp, [{"depth": 12.0, "mode": "time-optimal", "hold": 1.0, "timeout": 60}])
    sim_csv = os.path.join(tmp, "sim.csv")
    rec = Recording(s, topics=["uuv/vehicle_state", "uuv/thrust_command"])
    try:
        rec.start()
        s.start("plant_simulator", "uuv_plant_simulator", ["--arm", "--arm-delay", "0.2", "--trace", sim_csv])
        s.start("controller", "uuv_controller")
        s.start("trajectory_generator", "uuv_trajectory_generator")
        s.start("mission_planner", "uuv_mission_planner", ["--mission", m])
        states = rec.wait_rows("uuv/vehicle_state", lambda rs: (deepest(rs) or 0) >= 4.0, 60,
                               "vehicle mid-descent (>= 4 m)")
        check(deepest(states) >= 4.0, f"vehicle is mid-descent (recorded state at {deepest(states):.2f} m >= 4 m)")
        t_kill = s.kill("trajectory_generator")
        # HOLD flies the plan on to 12 m: wait for the vehicle to get there, then hold 2 s.
        def at_goal(rs):
            late = [float(r["depth_m"]) for r in rs if int(r["log_time_ns"]) > t_kill]
            return bool(late) and abs(late[-1] - 12.0) <= 0.01
        rec.wait_rows("uuv/vehicle_state", at_goal, 60, "vehicle at 12 m while the generator is down")
        time.sleep(2.0)
        t_restart = time.time_ns()
        s.start("trajectory_generator", "uuv_trajectory_generator")
        rc = s.wait("mission_planner", 120)
        check(rc == 0, f"mission completed after the generator restart (exit {rc})\n{s.tail('mission_planner')}")
        rec.stop()
    finally:
        s.stop_all()
    states = rec.rows("uuv/vehicle_state")
    window = [float(r["depth_m"]) for r in states
              if t_restart - 1_500_000_000 <= int(r["log_time_ns"]) <= t_restart - 500_000_000]
    check(len(window) >= 50, f"{len(window)} recorded states in the second before the restart")
    z1, z2 = (window[0], window[-1]) if window else (None, None)
    drift = max(window) - min(window) if window else float("nan")
    check(window and drift < 0.02,
          f"holding depth while the generator is down ({z1} m -> {z2} m, spread {drift * 1e3:.1f} mm in 1 s)")
    check(window and abs(window[-1] - 12.0) <= 0.05,
          f"the active plan was flown to its end while the generator was down (z = {z2} m, goal 12 m)")
    cmds = rec.rows("uuv/thrust_command")
    before_kill = [r["mode"] for r in cmds if int(r["log_time_ns"]) <= t_kill]
    check(before_kill and before_kill[-1] == "TRACKING", f"the controller was tracking at the kill "
                                                         f"(last recorded mode {before_kill[-1:]})")
    down = [r for r in cmds if t_kill < int(r["log_time_ns"]) <= t_restart]
    fs = next((r for r in down if r["mode"] == "HOLD"), None)
    check(fs is not None, "the controller's commands went TRACKING -> HOLD after the kill")
    if fs is not None:
        late_ms = (int(fs["log_time_ns"]) - t_kill) / 1e6
        print(f"  first HOLD command {late_ms:.0f} ms after the kill")
        # The plan writer's lease is 1 s, but Fast DDS 2.9 lets the other alive writers of the
        # dead generator's participant mask it until the participant lease (3 s) expires.
        check(late_ms <= 4500, f"HOLD within 4.5 s of the kill ({late_ms:.0f} ms)")
    check(down and down[-1]["mode"] == "HOLD",
          f"still HOLD when the generator restarts ({down[-1]['mode'] if down else 'no command'})")
    back = [r for r in after(cmds, t_restart) if r["mode"] == "TRACKING"]
    check(len(back) > 0, f"TRACKING again after the generator restart ({len(back)} commands)")


def launch_text(args, name, subs):
    """The text of configs/launch/NAME with each (old, new) of `subs` replaced; each old text
    must be there (a launch file that changed under the test fails it by name)."""
    text = open(os.path.join(os.path.abspath(args.repo), "configs", "launch", name)).read()
    for a, b in subs:
        check(a in text, f"{name} contains '{a}'")
        text = text.replace(a, b)
    return text


def standby_launch_file(args, tmp, mission_path):
    """configs/launch/sim_standby.yaml with absolute paths, its outputs in tmp and reports."""
    cfg = os.path.join(os.path.abspath(args.repo), "configs")
    ctl_args = '--profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}"]'
    text = launch_text(args, "sim_standby.yaml", [
        ("${launch_dir}/../../recordings", tmp),
        ("vehicle: ../vehicles/", f"vehicle: {cfg}/vehicles/"),
        ("profiles: ../dds/", f"profiles: {cfg}/dds/"),
        ("mission: ../missions/demo.yaml", f"mission: {mission_path}"),
        ('--mission, "${mission}"]', f'--mission, "${{mission}}", --report, "{tmp}/mission.json"]'),
    ])
    # The two controllers' argument lists end alike: give each its own report.
    head, sep, rest = text.partition("  - name: controller_standby")
    check(sep != "" and head.count(ctl_args) >= 1, "sim_standby.yaml names the primary and the standby")
    i = head.rfind(ctl_args)
    head = head[:i] + ctl_args[:-1] + f', --report, "{tmp}/primary.json"]' + head[i + len(ctl_args):]
    j = rest.find(ctl_args)
    rest = rest[:j] + ctl_args[:-1] + f', --report, "{tmp}/standby.json"]' + rest[j + len(ctl_args):]
    path = os.path.join(tmp, "sim_standby.yaml")
    with open(path, "w") as f:
        f.write(head + sep + rest)
    return path


def pid_with_strength(name, strength):
    """The pid of a running `name` whose environment carries UUV_OWNERSHIP_STRENGTH=strength."""
    want = f"UUV_OWNERSHIP_STRENGTH={strength}".encode()
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/comm") as f:
                if f.read().strip() != name:
                    continue
            with open(f"/proc/{d}/environ", "rb") as f:
                if want in f.read().split(b"\0"):
                    return int(d)
        except OSError:
            continue
    return None


@case
def standby_resume(args, tmp):
    """configs/launch/sim_standby.yaml: the primary controller is SIGSTOPped for 5 s mid-dive
    (the standby flies meanwhile) and resumed. A resumed controller whose last state is older
    than the stale bound commands nothing from its stale view: no failsafe command from it
    after the resume (nor from anyone in the run), and the two controllers' commands for the
    the thrusters see no swing when the primary takes them back (the recorder reads the
    EXCLUSIVE topic as the thrusters do: the owner's commands); the mission completes within
    its tolerances."""
    m = mission(tmp, [{"depth": 20.0, "mode": "energy-saving", "hold": 1.0, "timeout": 90, "tolerance": 0.05}])
    launch = standby_launch_file(args, tmp, m)
    log_path = os.path.join(tmp, "launch.log")
    log = open(log_path, "wb")
    p = subprocess.Popen([os.path.join(args.bin, "uuv_launch"), launch, "--bin-dir", args.bin,
                          "--domain", str(args.domain)], stdout=log, stderr=subprocess.STDOUT,
                         stdin=subprocess.DEVNULL, start_new_session=True)
    stopped = None
    try:
        # Mid-dive: the planner's status line (every second) reports a depth below 3 m.
        end = time.time() + 60
        while time.time() < end and p.poll() is None:
            text = open(log_path, errors="replace").read()
            zs = [float(x) for x in re.findall(r"moving, z = ([0-9.]+) m", text)]
            if zs and zs[-1] >= 3.0:
                break
            time.sleep(0.2)
        primary = pid_with_strength("uuv_controller", 100)
        check(primary is not None, "the primary controller (ownership strength 100) is running")
        os.kill(primary, signal.SIGSTOP)
        stopped = primary
        time.sleep(5.0)
        os.kill(primary, signal.SIGCONT)
        t_resume = time.time_ns()
        stopped = None
        rc = p.wait(timeout=180)
    except subprocess.TimeoutExpired:
        rc = None
    finally:
        if stopped is not None:
            os.kill(stopped, signal.SIGCONT)
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGTERM)
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        log.close()
    text = open(log_path, errors="replace").read()
    tail = "\n".join("    " + line for line in text.splitlines()[-30:])
    check(rc == 0, f"uuv_launch sim_standby.yaml: the mission completed (exit {rc})\n{tail}")
    with open(os.path.join(tmp, "mission.json")) as f:
        rep = json.load(f)
    for i, leg in enumerate(rep["legs"]):
        check(leg["done"] and leg["max_depth_err_m"] <= 0.05,
              f"leg {i + 1} done, max depth error {leg['max_depth_err_m'] * 1e3:.1f} mm <= 50 mm")
    with open(os.path.join(tmp, "primary.json")) as f:
        primary_rep = json.load(f)
    modes = primary_rep["modes"]
    print(f"  primary: modes {json.dumps(modes)}, silent no-state checks {primary_rep['no_state_silent']}")
    check(primary_rep["no_state_silent"] > 0, "the resumed primary saw its stale view and stayed silent")
    # The thrusters' view: the recorder reads the EXCLUSIVE topic as they do (the owner's
    # commands). Around the resume no failsafe reaches them: the resumed primary commands
    # nothing from its stale view. Elsewhere a failsafe is the right answer only to a real gap
    # in the state stream (a state stream that stalls for a deadline on a loaded host): each one
    # must follow such a gap in the recorded states.
    cmds = export_csv(args, os.path.join(tmp, "latest.mcap"), "uuv/thrust_command", tmp)
    states = export_csv(args, os.path.join(tmp, "latest.mcap"), "uuv/vehicle_state", tmp)
    failsafe = [r for r in cmds if r["mode"].startswith("FAILSAFE")]
    at_resume = [r for r in failsafe if t_resume - 100_000_000 <= int(r["log_time_ns"]) <= t_resume + 2_000_000_000]
    check(not at_resume, f"no failsafe command on the wire within 2 s of the resume ({len(at_resume)}: "
                         f"{sorted({r['mode'] for r in at_resume})})")
    deadline_ns = int(2.5 * 1e9 / 100)  # configs/launch/sim_standby.yaml: 2.5 periods at 100 Hz
    stamps = sorted(int(r["stamp_ns"]) for r in states)
    gaps = [(a, b) for a, b in zip(stamps, stamps[1:]) if b - a >= deadline_ns]

    def after_gap(r):
        t = int(r["publish_time_ns"])
        return any(a <= t <= b + 1_000_000_000 for a, b in gaps)

    unexplained = [r for r in failsafe if r not in at_resume and not after_gap(r)]
    print(f"  failsafe commands on the wire: {len(failsafe)} ({len(failsafe) - len(unexplained)} after a state "
          f"gap of a deadline or more; {len(gaps)} such gaps in the recorded states)")
    check(not unexplained, f"every other failsafe command on the wire follows a gap in the state stream "
                           f"({len(unexplained)} do not)")
    steps = [(int(b["log_time_ns"]), abs(float(b["heave_force_n"]) - float(a["heave_force_n"])))
             for a, b in zip(cmds, cmds[1:])]
    near = [d for t, d in steps if abs(t - t_resume) <= 500_000_000]
    away = [d for t, d in steps if abs(t - t_resume) > 500_000_000]
    check(near and away, f"commands recorded around the resume ({len(near)}) and away from it ({len(away)})")
    if near and away:
        check(max(near) <= max(away) + 1.0,
              f"no command swing at the handover: largest step within 0.5 s of the resume {max(near):.2f} N "
              f"<= the plan's own largest step {max(away):.2f} N (+ 1 N)")


def export_csv(args, mcap, topic, tmp):
    out = os.path.join(tmp, topic.replace("/", "_") + ".csv")
    r = subprocess.run([os.path.join(args.bin, "uuv_bag"), "export", mcap, "--topic", topic, "--csv", out],
                       capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        raise Failure(f"uuv_bag export {mcap} --topic {topic}: exit {r.returncode}: {r.stderr.strip()}")
    return read_csv(out)


@case
def restart_controller_repeatedly(args, tmp):
    """kill -9 and an immediate restart of the controller, five times during one long descent:
    every restarted controller matches its peers and tracks again (regression: with Fast DDS
    2.9.1 shared memory a restarted controller sometimes never matched the setpoint writer)."""
    s = Stack(args, tmp)
    m = mission(tmp, [{"depth": 60.0, "mode": "energy-saving", "hold": 1.0, "timeout": 600}])
    cycles, bound_s = 5, 15.0  # the dead participant's lease is 3 s (profiles.xml)
    rec = Recording(s, topics=["uuv/thrust_command"])
    tracking = lambda rs: any(r["mode"] == "TRACKING" for r in rs)  # noqa: E731
    try:
        rec.start()
        s.start("plant_simulator", "uuv_plant_simulator", ["--arm", "--arm-delay", "0.2"])
        s.start("controller", "uuv_controller")
        s.start("trajectory_generator", "uuv_trajectory_generator")
        s.start("mission_planner", "uuv_mission_planner", ["--mission", m])
        rows = rec.wait_rows("uuv/thrust_command", lambda rs: sum(r["mode"] == "TRACKING" for r in rs) >= 10,
                             30, "10 TRACKING commands before the first kill")
        first = [r for r in rows if r["mode"] == "TRACKING"]
        forces = [float(r["heave_force_n"]) for r in first]
        check(all(math.isfinite(f) for f in forces) and any(f != 0.0 for f in forces),
              f"controller tracking before the first kill: {len(first)} recorded TRACKING commands, "
              f"finite, not all 0 N (heave {min(forces):.1f} .. {max(forces):.1f} N)")
        for i in range(cycles):
            s.kill("controller")
            time.sleep(0.3)
            t0 = time.time()
            t0_ns = time.time_ns()
            s.start("controller", "uuv_controller")
            try:
                rec.wait_rows("uuv/thrust_command", lambda rs: tracking(after(rs, t0_ns)), bound_s,
                              f"restart {i + 1}/{cycles}: TRACKING")
                ok = True
            except Failure as e:
                print(f"  {e}")
                ok = False
            check(ok, f"restart {i + 1}/{cycles}: the new controller's commands are TRACKING after "
                      f"{time.time() - t0:.1f} s (bound {bound_s:g} s)\n{s.tail('controller')}")
            time.sleep(1.0)
    finally:
        s.stop_all()


@case
def bad_goals(args, tmp):
    """Every bad goal is rejected with its reason; the vehicle keeps its current behaviour."""
    s = Stack(args, tmp)
    goal = os.path.join(args.bin, "uuv_goal")

    def send(*extra):
        r = subprocess.run([goal] + s.common() + list(extra) + ["--timeout", "20"],
                           capture_output=True, text=True, timeout=60)
        return r.returncode, (r.stdout + r.stderr).strip()

    rec = Recording(s, topics=["uuv/goal_status"])
    bad = [(2, "nan", [], "finite"), (3, "inf", [], "finite"), (4, "-inf", [], "finite"),
           (5, "-1", [], "negative"), (6, "1e6", [], "maximum depth"),
           (7, "6", ["--mode", "timed", "--arrival-time", "0.1"], "infeasible")]
    try:
        rec.start()
        s.start("plant_simulator", "uuv_plant_simulator", ["--trace", os.path.join(tmp, "sim.csv")])
        s.start("controller", "uuv_controller")
        s.start("trajectory_generator", "uuv_trajectory_generator")
        rec.wait_matched(["uuv/goal_status"])  # every status below must be recorded
        rc, out = send("--depth", "3", "--mode", "time-optimal", "--goal-id", "1")
        check(rc == 0, f"valid goal accepted: uuv_goal exit {rc} ({out})")
        for gid, depth, extra, needle in bad:
            rc, out = send("--depth", depth, "--goal-id", str(gid), *extra)
            check(rc == 3, f"goal depth={depth} {' '.join(extra)}: uuv_goal exit {rc} (3 = rejected): {out}")
        bad_ids = {gid for gid, _, _, _ in bad}

        def settled(rs):
            ids = {int(r["goal_id"]) for r in rs}
            reached = any(int(r["goal_id"]) == 1 and r["state"] == "REACHED" for r in rs)
            return bad_ids <= ids and reached

        # Every rejection recorded and the accepted goal reached; then 1 s more of holding, so
        # that a late effect of a bad goal would still show in the trace.
        rec.wait_rows("uuv/goal_status", settled, 30, "every bad goal's status recorded and goal 1 REACHED")
        time.sleep(1.0)
        rec.stop()
    finally:
        s.stop_all()
    status = rec.rows("uuv/goal_status")
    by_goal = {}
    for r in status:
        by_goal.setdefault(int(r["goal_id"]), []).append(r)
    for gid, depth, extra, needle in bad:
        rs = by_goal.get(gid, [])
        states = [r["state"] for r in rs]
        check(states == ["REJECTED"] and needle in rs[0]["reason"],
              f"goal {gid} (depth={depth} {' '.join(extra)}): recorded status {states}, reason "
              f"'{rs[0]['reason'] if rs else ''}' names '{needle}'")
    first = [r["state"] for r in by_goal.get(1, [])]
    check(first and first[0] in ("ACCEPTED", "ACTIVE") and "ABORTED" not in first and "REJECTED" not in first,
          f"goal 1 accepted and never aborted by the bad goals (recorded {first})")
    rows = read_csv(os.path.join(tmp, "sim.csv"))
    z = float(rows[-1]["z"])
    check(abs(z - 3.0) < 0.05, f"vehicle kept the accepted goal: final depth {z:.3f} m")


@case
def two_vehicles(args, tmp):
    """Two vehicles with different ids on one domain do not disturb each other."""
    s = Stack(args, tmp)
    ma = mission(tmp, [{"depth": 3.0, "mode": "time-optimal", "hold": 1.0}], "a.yaml")
    mb = mission(tmp, [{"depth": 6.0, "mode": "energy-saving", "hold": 1.0}], "b.yaml")
    try:
        for vid, m in (("alpha", ma), ("bravo", mb)):
            s.start(f"sim_{vid}", "uuv_plant_simulator", ["--trace", os.path.join(tmp, f"{vid}.csv")], vehicle_id=vid)
            s.start(f"ctl_{vid}", "uuv_controller", vehicle_id=vid)
            s.start(f"gen_{vid}", "uuv_trajectory_generator", vehicle_id=vid)
            s.start(f"mp_{vid}", "uuv_mission_planner", ["--mission", m], vehicle_id=vid)
        for vid in ("alpha", "bravo"):
            rc = s.wait(f"mp_{vid}", 120)
            check(rc == 0, f"mission of {vid} completed (exit {rc})")
    finally:
        s.stop_all()
    for vid, target in (("alpha", 3.0), ("bravo", 6.0)):
        z = float(read_csv(os.path.join(tmp, f"{vid}.csv"))[-1]["z"])
        check(abs(z - target) < 0.05, f"{vid} ended at {z:.3f} m (target {target} m)")


def run_cases(cases, prefix, extra_args=()):
    """Command line of every e2e script: CASE --bin --repo --domain [--keep] (+ extra_args,
    (flag, help) pairs). Runs one case in a temporary directory, kept on failure."""
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=sorted(cases))
    ap.add_argument("--bin", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--keep", help="keep logs and files in this directory")
    for flag, help_text in extra_args:
        ap.add_argument(flag, help=help_text)
    args = ap.parse_args()
    tmp = args.keep or tempfile.mkdtemp(prefix=f"{prefix}-{args.case}-")
    os.makedirs(tmp, exist_ok=True)
    print(f"{args.case}: domain {args.domain}, files in {tmp}")
    try:
        cases[args.case](args, tmp)
    except Failure as e:
        print(f"FAILED: {e}\n(logs and files kept in {tmp})")
        return 1
    except Skip as e:
        print(f"SKIPPED: {e}\n(logs and files kept in {tmp})")
        return 77
    print(f"PASSED {args.case}")
    if not args.keep:
        subprocess.run(["rm", "-rf", tmp])
    return 0


if __name__ == "__main__":
    sys.exit(run_cases(CASES, "uuv-e2e"))
