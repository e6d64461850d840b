#!/usr/bin/env python3
"""Loop benchmark of the distributed stack (`make bench`).

For each rate: a bare Fast DDS ping-pong with the same message types and QoS (the baseline),
then the real stack (simulator, driver, controller, generator, mission planner) on a long
descent, both in the same run. Reports state->command latency at the simulator (p50, p99,
max), deadline misses, and each service's CPU share and resident memory, against the
targets: stack p99 <= 1.25 x bare p99; zero deadline misses at 1 kHz; each service < 5 % of a
core at 100 Hz and < 40 MB resident.

  python3 bench/loop_bench.py --bin build/bin --repo . [--duration 10] [--duration-1k 60]
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "e2e"))
import e2e  # noqa: E402

SERVICES = [("plant_simulator", "uuv_plant_simulator"), ("thruster_driver", "uuv_thruster_driver"),
            ("controller", "uuv_controller"), ("trajectory_generator", "uuv_trajectory_generator"),
            ("mission_planner", "uuv_mission_planner")]


# SCHED_FIFO priorities with --rt (the order a vehicle would use: the state -> command path
# first). The bare ping-pong gets the top priority on both sides, so the ratio compares like
# with like.
RT_PRIORITY = {"plant_simulator": 80, "controller": 80, "thruster_driver": 70,
               "trajectory_generator": 60, "mission_planner": 50, "pingpong": 80}


def rt_args(args, name):
    return ["--rt-priority", str(RT_PRIORITY[name])] if args.rt else []


def pingpong(args, rate, duration, tmp, domain):
    exe = os.path.join(args.bin, "uuv_dds_pingpong")
    prof = os.path.join(args.repo, "configs/dds/profiles.xml")
    common = ["--domain", str(domain), "--profiles", prof, "--rate", str(rate)] + rt_args(args, "pingpong")
    echo = subprocess.Popen([exe, "--role", "echo"] + common, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    report = os.path.join(tmp, f"ping_{rate}.json")
    try:
        subprocess.run([exe, "--role", "ping", "--duration", str(duration), "--report", report] + common,
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=duration + 60)
    finally:
        os.killpg(echo.pid, signal.SIGTERM)
        echo.wait(timeout=10)
    with open(report) as f:
        return json.load(f)


def timer_floor(args, rate, duration, tmp, deadline_periods=2.5):
    """The machine's floor: ticks of a bare (SCHED_FIFO when --rt) 1/rate timer thread that woke
    later than deadline - period, i.e. deadline misses no DDS software could avoid here."""
    exe = os.path.join(args.bin, "bench_timer_jitter")
    report = os.path.join(tmp, f"timer_{rate}.json")
    late_us = (deadline_periods - 1.0) * 1e6 / rate
    subprocess.run([exe, "--rate", str(rate), "--duration", str(duration), "--late-us", str(late_us),
                    "--report", report] + rt_args(args, "pingpong"),
                   check=True, stdout=subprocess.DEVNULL, timeout=duration + 60)
    with open(report) as f:
        return json.load(f)


def stack(args, rate, duration, tmp, domain):
    ns = argparse.Namespace(bin=args.bin, repo=args.repo, domain=domain)
    s = e2e.Stack(ns, tmp, rate=rate, deadline_periods=2.5)
    m = e2e.mission(tmp, [{"depth": 150.0, "mode": "time-optimal", "hold": 1.0, "timeout": 600}], f"bench_{rate}.yaml")
    reports = {}
    try:
        for name, exe in SERVICES:
            rep = os.path.join(tmp, f"{name}_{rate}.json")
            reports[name] = rep
            extra = ["--report", rep] + rt_args(args, name)
            if name == "thruster_driver":
                extra += ["--arm", "--arm-delay", "0.2"]
            if name == "mission_planner":
                extra += ["--mission", m]
            s.start(f"{name}", exe, extra)
        time.sleep(duration + 3.0)  # + discovery and start-up
    finally:
        s.stop_all()
    out = {}
    for name, rep in reports.items():
        try:
            with open(rep) as f:
                out[name] = json.load(f)
        except (OSError, ValueError) as e:
            out[name] = {"error": str(e), "log": s.tail(name, 10)}
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--duration", type=float, default=10.0, help="seconds per run at 100 Hz")
    ap.add_argument("--duration-1k", type=float, default=60.0, help="seconds per run at 1 kHz")
    ap.add_argument("--json", help="write all results here")
    ap.add_argument("--rt", choices=("auto", "on", "off"), default="auto",
                    help="real-time scheduling (--rt-priority) of every process: auto = on as root")
    args = ap.parse_args()
    args.rt = args.rt == "on" or (args.rt == "auto" and os.geteuid() == 0)
    print("scheduling:", "SCHED_FIFO " + ", ".join(f"{k} {v}" for k, v in RT_PRIORITY.items())
          if args.rt else "normal (SCHED_OTHER); --rt on needs root or CAP_SYS_NICE", flush=True)
    tmp = tempfile.mkdtemp(prefix="uuv-bench-")
    results = {}
    ok = True
    for rate, dur, dom in ((100, args.duration, 91), (1000, args.duration_1k, 92)):
        print(f"--- {rate} Hz, {dur:g} s ---", flush=True)
        floor = timer_floor(args, rate, dur, tmp)
        bare = pingpong(args, rate, dur, tmp, dom)
        st = stack(args, rate, dur, tmp, dom + 10)
        results[rate] = {"timer": floor, "bare": bare, "stack": st}
        fl = floor["late_us"]
        print(f"bare timer wake-up late p50 {fl['p50']:7.1f} us  p99 {fl['p99']:8.1f} us  max {fl['max']:8.1f} us"
              f"   ({floor['ticks_late']} of {floor['ticks']} ticks > {floor['late_limit_us']:g} us late:"
              " the machine's floor of deadline misses)")
        sim = st.get("plant_simulator", {})
        lat = sim.get("latency_us", {})
        b = bare["latency_us"]
        print(f"bare ping-pong   p50 {b['p50']:8.1f} us  p99 {b['p99']:8.1f} us  max {b['max']:8.1f} us")
        if lat:
            print(f"stack state->cmd p50 {lat['p50']:8.1f} us  p99 {lat['p99']:8.1f} us  max {lat['max']:8.1f} us"
                  f"   (p99 ratio {lat['p99'] / b['p99']:.2f}, target <= 1.25)")
            ok &= lat["p99"] <= 1.25 * b["p99"]
        misses = sum(int(r.get("deadline_missed_offered", 0)) + int(r.get("deadline_missed_requested", 0))
                     for r in st.values() if isinstance(r, dict))
        print(f"deadline misses (all services, offered + requested): {misses}"
              + ("   (target 0)" if rate == 1000 else "")
              + "; " + ", ".join(f"{n} {int(r.get('deadline_missed_offered', 0))}/{int(r.get('deadline_missed_requested', 0))}"
                                 for n, r in st.items() if isinstance(r, dict)) + " (offered/requested)")
        if rate == 1000:
            ok &= misses == 0
        print(f"{'service':22s} {'cpu % of a core':>16s} {'rss MB':>8s}")
        for name, r in st.items():
            if "cpu_s" not in r:
                print(f"{name:22s} {'no report':>16s}  {r.get('error', '')}")
                ok = False
                continue
            dur_s = float(r.get("duration_s", dur + 3.0)) or (dur + 3.0)
            cpu = 100.0 * float(r["cpu_s"]) / dur_s
            rss = float(r["rss_bytes"]) / 1e6
            print(f"{name:22s} {cpu:16.2f} {rss:8.1f}")
            if rate == 100:
                ok &= cpu < 5.0 and rss < 40.0
    results["scheduling"] = {k: (v if args.rt else 0) for k, v in RT_PRIORITY.items()}
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)
    print("targets:", "all met" if ok else "NOT all met (see above)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
