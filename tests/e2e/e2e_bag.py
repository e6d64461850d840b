#!/usr/bin/env python3
"""End-to-end tests of uuv_bag (record / info / export / recover / play) and uuv_plot.

  python3 e2e_bag.py CASE --bin BUILD/bin --repo REPO --domain N [--keep DIR] [--artifacts DIR]

Cases (tests/e2e/bag.cmake, domains 80-89; a case may use --domain and --domain + 1):
  lockstep_replay  record a lockstep scenario, replay its states + setpoints into a fresh
                   controller (play --lockstep): same commands (<= 1e-12 N), same count.
                   --artifacts DIR: keeps the recording (lockstep.mcap + lockstep.expect)
                   for the @mcap/core verification and the plot smoke test.
  burst_10k        10 000 GoalStatus samples at 1 kHz (reliable) while recording: all of
                   them, in order, publish_time = source timestamps, log_time monotone.
  kill9_recover    SIGKILL of the recorder mid-run: readable by scanning up to the last
                   complete chunk, export works, recover makes it indexed.
"""
import argparse
import csv
import json
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from e2e import Failure, Stack, bench_arming, check, run_cases, mission, read_csv  # noqa: E402

CASES = {}


def case(fn):
    CASES[fn.__name__] = fn
    return fn


class BagStack(Stack):
    """Stack with programs started without the common options, and an optional nice value
    for the services (not for the recorder, see lockstep_replay)."""

    def __init__(self, *a, nice=0, **kw):
        super().__init__(*a, **kw)
        self.nice = nice

    def popen(self, name, cmd, nice=0):
        log_path = os.path.join(self.tmp, name + ".log")
        log = open(log_path, "ab", buffering=0)
        env = dict(os.environ, FASTRTPS_DEFAULT_PROFILES_FILE=self.profiles)
        p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                             start_new_session=True, env=env,
                             preexec_fn=(lambda: os.nice(nice)) if nice else None)
        self.procs[name] = p
        self.logs[name] = log_path
        return p

    def start(self, name, exe, extra=(), vehicle_id="e2e-1"):
        extra = bench_arming(exe, extra)
        cmd = [os.path.join(self.bin, exe)] + self.common(vehicle_id) + extra
        p = self.popen(name, cmd, self.nice)
        print(f"  started {name} (pid {p.pid}{f', nice {self.nice}' if self.nice else ''}): "
              f"{' '.join(cmd[:1] + list(extra))}")
        return p

    def start_raw(self, name, exe, args):
        """Starts a program without the common service options."""
        p = self.popen(name, [os.path.join(self.bin, exe)] + list(args))
        print(f"  started {name} (pid {p.pid}): {' '.join([exe] + list(args))}")
        return p


def bag(args, *cmd, check_rc=True, timeout=120):
    r = subprocess.run([os.path.join(args.bin, "uuv_bag")] + list(cmd), capture_output=True, text=True,
                       timeout=timeout)
    if check_rc and r.returncode != 0:
        raise Failure(f"uuv_bag {' '.join(cmd)} exited {r.returncode}:\n{r.stdout}\n{r.stderr}")
    return r


def start_recorder(s, out, extra=()):
    """uuv_bag record with the common options (subcommand first), never niced."""
    cmd = [os.path.join(s.bin, "uuv_bag"), "record", "-o", out] + s.common() + list(extra)
    p = s.popen("recorder", cmd)
    print(f"  started recorder (pid {p.pid}): uuv_bag record -o {out} {' '.join(extra)}")
    s.wait_for_log("recorder", "recording", 30)
    return p


def stop_recorder(s, sig=signal.SIGTERM):
    p = s.procs["recorder"]
    os.killpg(p.pid, sig)
    rc = p.wait(timeout=60)
    return rc


def info_of(args, path):
    out = bag(args, "info", path).stdout
    print("  " + "\n  ".join(out.strip().splitlines()))
    topics = {}
    total = None
    for line in out.splitlines():
        if line.startswith("messages:"):
            total = int(line.split()[1])
        parts = line.split()
        if line.startswith("  ") and len(parts) > 3 and parts[3] == "msgs":
            topics[parts[0]] = int(parts[2])
    return out, total, topics


def wait_recorder_matched(s, topics, timeout=30):
    """Waits until the recorder logged a matched writer on every topic of `topics`."""
    for t in topics:
        s.wait_for_log("recorder", f"{t}: 1 writer(s) matched", timeout)


def seq_gaps(seqs):
    """Missing values in 1..max(seqs)."""
    have = set(seqs)
    return [q for q in range(1, max(have) + 1) if q not in have] if have else []


@case
def lockstep_replay(args, tmp):
    """Record a lockstep run; replay states + setpoints into a fresh controller: same commands."""
    # The lockstep loop steps as fast as the simulator, controller and generator answer each
    # other (1-3 kHz here) and never waits for the recorder, a third party that must keep up with
    # ~5 samples per step. On a loaded 2-core machine the services therefore run at nice 10:
    # the loop slows down (the results are the same, it is lockstep) rather than outrun
    # the recorder.
    s = BagStack(args, tmp, rate=100, clock="lockstep", nice=10)
    steps = 1000  # states recorded and replayed, at least
    # The simulator runs 20 % longer: when it exits, its participant goes and with it any of
    # its samples still queued at the recorder (received, not processed yet: the recorder
    # can lag by a few hundred steps on a loaded machine). The recording then ends before
    # the simulator's last states; play --lockstep stops there.
    duration = 1.2 * steps / 100
    rec = os.path.join(tmp, "lockstep.mcap")
    m = mission(tmp, [{"depth": 6.0, "mode": "time-optimal", "hold": 1.0}])
    if args.artifacts:  # the tests that use the recording must not find an older one
        for name in ("lockstep.mcap", "lockstep.expect"):
            if os.path.exists(os.path.join(args.artifacts, name)):
                os.remove(os.path.join(args.artifacts, name))
    try:
        start_recorder(s, rec, ["--report", os.path.join(tmp, "record.json")])
        # The lockstep loop never waits for the recorder, so it is held until the recorder
        # has matched every writer: without a goal the generator writes no setpoint, the
        # controller waits for the first one and the simulator republishes state 0. The
        # goal (transient-local) then starts the run.
        s.start("trajectory_generator", "uuv_trajectory_generator")
        s.start("controller", "uuv_controller")
        s.start("plant_simulator", "uuv_plant_simulator", ["--duration", str(duration)])
        wait_recorder_matched(s, ["uuv/vehicle_state", "uuv/depth_setpoint", "uuv/thrust_command",
                                  "uuv/goal_status"])
        time.sleep(0.5)  # the writers' side of the same matches
        s.start("mission_planner", "uuv_mission_planner", ["--mission", m])
        rc = s.wait("plant_simulator", 240)
        check(rc == 0, f"lockstep simulator finished its {duration} s (exit {rc})")
        time.sleep(0.5)
        rc = stop_recorder(s)
        check(rc == 0, f"recorder closed the file on SIGTERM (exit {rc})")
    finally:
        s.stop_all()
    with open(os.path.join(tmp, "record.json")) as f:
        rep = json.load(f)
    print("  record report:", json.dumps(rep))
    out, total, topics = info_of(args, rec)
    check("index:       indexed" in out, "the recording is indexed (summary)")
    check(rep["messages_dropped"] == 0, f"the recorder dropped no sample ({rep['messages_dropped']})")
    last = {}
    for topic, name in (("uuv/vehicle_state", "states"), ("uuv/depth_setpoint", "setpoints")):
        path = os.path.join(tmp, name + ".csv")
        bag(args, "export", rec, "--topic", topic, "--csv", path)
        seqs = [int(r["seq"]) for r in read_csv(path)]
        gaps = seq_gaps(seqs)
        check(seqs and not gaps, f"every {name[:-1]} from seq 1 to {max(seqs or [0])} is in the recording "
                                 f"(missing: {gaps[:10]})")
        last[name] = max(seqs)
    check(last["states"] > steps, f"states up to seq {last['states']} recorded (at least {steps} steps; the "
                                  f"simulator made {int(round(duration * 100))})")
    rec_cmd = os.path.join(tmp, "rec_commands.csv")
    bag(args, "export", rec, "--topic", "uuv/thrust_command", "--csv", rec_cmd)
    recorded = [r for r in read_csv(rec_cmd) if 0 < int(r["state_seq"]) <= last["states"]]
    answered = {int(r["state_seq"]) for r in recorded}
    check(len(answered) == last["states"],
          f"{len(recorded)} recorded ThrustCommands answer every recorded state ({len(answered)} of {last['states']})")

    # Replay into a fresh controller, alone, on its own domain.
    args2 = argparse.Namespace(**vars(args))
    args2.domain = args.domain + 1
    s2 = BagStack(args2, tmp, rate=100, clock="lockstep")
    replay_csv = os.path.join(tmp, "replay_commands.csv")
    try:
        s2.start("controller2", "uuv_controller")
        cmd = [os.path.join(args.bin, "uuv_bag"), "play", rec, "--lockstep", "--commands-csv", replay_csv,
               "--wait-match", "30", "--step-timeout", "2", "--domain", str(s2.domain), "--profiles", s2.profiles,
               "--clock", "lockstep", "--control-rate", "100"]
        t0 = time.time()
        try:
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        except subprocess.TimeoutExpired:
            raise Failure("play --lockstep did not finish within 300 s")
        print("  " + (r.stdout + r.stderr).strip().replace("\n", "\n  "))
        check(r.returncode == 0, f"play --lockstep completed without a timeout (exit {r.returncode}, {time.time() - t0:.1f} s)")
    finally:
        s2.stop_all()
    replay = [r for r in read_csv(replay_csv) if int(r["state_seq"]) != 0]
    check(len(replay) == len(recorded), f"replay produced {len(replay)} commands, recording has {len(recorded)}")
    worst, seq_mismatch = 0.0, 0
    for a, b in zip(recorded, replay):
        if a["state_seq"] != b["state_seq"]:
            seq_mismatch += 1
        worst = max(worst, abs(float(a["heave_force_n"]) - float(b["heave_force_n"])))
    print(f"  max |heave_force_n difference| = {worst:.3e} N over {len(replay)} commands")
    check(seq_mismatch == 0, "the commands answer the same states in the same order")
    check(worst <= 1e-12, "every replayed command equals the recorded one to 1e-12 N")
    if args.artifacts:
        os.makedirs(args.artifacts, exist_ok=True)
        dst = os.path.join(args.artifacts, "lockstep.mcap")
        subprocess.run(["cp", rec, dst], check=True)
        with open(os.path.join(args.artifacts, "lockstep.expect"), "w") as f:
            f.write(",".join(f"{t}={n}" for t, n in sorted(topics.items()) if n > 0) + "\n")
        print(f"  recording kept as {dst}")


@case
def burst_10k(args, tmp):
    """10 000 reliable samples at 1 kHz: all recorded, in order, with the right time stamps."""
    s = BagStack(args, tmp)
    rec = os.path.join(tmp, "burst.mcap")
    report = os.path.join(tmp, "record.json")
    n = 10000
    try:
        start_recorder(s, rec, ["--topics", "uuv/goal_status", "--chunk-duration", "0.5", "--report", report])
        s.start_raw("publisher", "bag_burst_pub", ["--domain", str(s.domain), "--profiles", s.profiles,
                                                   "--count", str(n), "--rate", "1000", "--vehicle-id", "e2e-1"])
        rc = s.wait("publisher", 120)
        check(rc == 0, f"publisher sent {n} samples, all acknowledged (exit {rc}): {s.log('publisher').strip()}")
        time.sleep(0.5)
        rc = stop_recorder(s)
        check(rc == 0, f"recorder exit {rc}")
    finally:
        s.stop_all()
    with open(report) as f:
        rep = json.load(f)
    print("  record report:", json.dumps(rep))
    out_csv = os.path.join(tmp, "burst.csv")
    bag(args, "export", rec, "--topic", "uuv/goal_status", "--csv", out_csv)
    rows = read_csv(out_csv)
    check(len(rows) == n, f"the recording holds {len(rows)} of {n} samples")
    seqs = [int(r["seq"]) for r in rows]
    check(seqs == list(range(1, n + 1)), "in publication order (seq 1..N)")
    err = max(abs(int(r["publish_time_ns"]) - int(r["stamp_ns"])) for r in rows)
    check(err <= 2, f"publish_time = the DDS source timestamp (max |publish_time - stamp| = {err} ns, "
                    "RTPS time has 2^-32 s resolution)")
    logs = [int(r["log_time_ns"]) for r in rows]
    check(all(b >= a for a, b in zip(logs, logs[1:])), "log_time monotone non-decreasing")
    lat = [int(r["log_time_ns"]) - int(r["publish_time_ns"]) for r in rows]
    lat_sorted = sorted(lat)
    print(f"  reception - source: min {lat_sorted[0] / 1e3:.1f} us, median {lat_sorted[n // 2] / 1e3:.1f} us, "
          f"max {lat_sorted[-1] / 1e3:.1f} us")
    check(min(lat) >= -1000, "log_time (reception) >= publish_time (source) on one host")
    span = (logs[-1] - logs[0]) / 1e9
    print(f"  recorded span {span:.2f} s ({n / span:.0f} Hz)")


@case
def kill9_recover(args, tmp):
    """kill -9 of the recorder: readable up to the last chunk, export works, recover indexes."""
    s = BagStack(args, tmp)
    rec = os.path.join(tmp, "crash.mcap")
    chunk = 0.5
    m = mission(tmp, [{"depth": 3.0, "mode": "time-optimal", "hold": 20.0}])
    try:
        s.start("plant_simulator", "uuv_plant_simulator")
        s.start("controller", "uuv_controller")
        s.start("trajectory_generator", "uuv_trajectory_generator")
        s.start("mission_planner", "uuv_mission_planner", ["--mission", m])
        start_recorder(s, rec, ["--chunk-duration", str(chunk)])
        time.sleep(4.0)
        t_kill = s.kill("recorder", signal.SIGKILL)
        check(s.procs["recorder"].returncode == -signal.SIGKILL, "recorder killed with SIGKILL")
    finally:
        s.stop_all()
    out, total, topics = info_of(args, rec)
    check("index:       scanned" in out, "info works on the killed file, by scanning")
    check(total and total > 0, f"{total} messages readable")
    st_csv = os.path.join(tmp, "states.csv")
    bag(args, "export", rec, "--topic", "uuv/vehicle_state", "--csv", st_csv)
    rows = read_csv(st_csv)
    check(len(rows) > 100, f"export of the killed file: {len(rows)} states")
    lost = (t_kill - int(rows[-1]["log_time_ns"])) / 1e9
    check(lost <= chunk + 0.5, f"the last readable state is {lost:.2f} s before the kill (chunk duration {chunk} s)")
    fixed = os.path.join(tmp, "crash_recovered.mcap")
    r = bag(args, "recover", rec, fixed)
    print("  " + r.stdout.strip())
    out2, total2, _ = info_of(args, fixed)
    check("index:       indexed" in out2, "the recovered file is indexed")
    check(total2 == total, f"recover kept every readable message ({total2} of {total})")


if __name__ == "__main__":
    sys.exit(run_cases(CASES, "uuv-e2e-bag", [("--artifacts", "lockstep_replay: keep the recording here")]))
