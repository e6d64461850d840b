#!/usr/bin/env python3
"""Lockstep speed of the distributed stack: the demo mission in lockstep at 100 Hz.

Runs the simulator, controller, trajectory generator and mission planner in lockstep
(configs/missions/demo.yaml, --duration S of simulated time), quiet and with two busy
processes (`python3 -c 'while 1: pass'`) saturating both cores, and prints per run:
  steps, wall time, speed (simulated / wall time, from the mission planner's report:
  first to last state), mean step time, and the simulator's step round trip
  (state k written -> its command taken) p50 / p99 [us] (report latency_us; step_us if the
  simulator reports it).
Where the wall time goes: per run also the step time p50/p99 (state write to state write),
the time inside the state write (KEEP_ALL back-pressure from a lagging reader), the CPU time
per step of every service (their reports' cpu_s / steps; 2 cores give at most 2 s of CPU per
wall second) and the controller's total wait for the generator's plan decisions. With --floor (default when
uuv_dds_pingpong is in --bin, a build with -DUUV_BUILD_BENCH=ON) the same conditions also run
the bare floor: one loopback round trip per step with the lockstep QoS and no work
(uuv_dds_pingpong --lockstep), i.e. the speed the stack could reach if it did nothing else.

  python3 bench/lockstep_bench.py --bin build/bin [--domain 110] [--runs 3] [--duration 48]
                                  [--json out.json]
Also printed per run: the controller's plan waits (states that had to wait for the generator's
watermark) and the 1-minute load average at the end of the run (the machine may be shared).
Run it inside a network namespace or on an otherwise quiet DDS domain.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def floor(args, domain, load, tmp):
    """Bare lockstep ping-pong under the same load: steps/s of one round trip per step."""
    exe = os.path.join(args.bin, "uuv_dds_pingpong")
    if not os.path.exists(exe):
        return {}
    rep = os.path.join(tmp, f"floor_{domain}_{load}.json")
    common = ["--domain", str(domain), "--profiles", args.profiles, "--lockstep", "--rate", "100"]
    spin = [subprocess.Popen([sys.executable, "-c", "while 1: pass"]) for _ in range(2 if load else 0)]
    echo = subprocess.Popen([exe, "--role", "echo"] + common, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        subprocess.run([exe, "--role", "ping", "--duration", str(args.duration), "--report", rep] + common,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=600, check=False)
    finally:
        for p in spin + [echo]:
            p.terminate()
        for p in spin + [echo]:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
    try:
        with open(rep) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def run(args, domain, load, tmp):
    common = ["--domain", str(domain), "--vehicle-id", "bench-1",
              "--vehicle", os.path.join(REPO, "configs/vehicles/seamor.yaml"),
              "--profiles", args.profiles,
              "--clock", "lockstep", "--rate", "100"]
    rep = {n: os.path.join(tmp, f"{n}_{domain}_{load}.json") for n in ("sim", "controller", "planner", "generator")}
    procs, spin = [], []
    out = subprocess.DEVNULL
    try:
        if load:
            spin = [subprocess.Popen([sys.executable, "-c", "while 1: pass"]) for _ in range(2)]
        nice = ["nice", "-n", str(args.nice_monitors)] if args.nice_monitors else []
        procs.append(subprocess.Popen(nice + [os.path.join(args.bin, "uuv_trajectory_generator")] + common +
                                      ["--report", rep["generator"]], stdout=out, stderr=out))
        procs.append(subprocess.Popen([os.path.join(args.bin, "uuv_controller")] + common +
                                      ["--report", rep["controller"]], stdout=out, stderr=out))
        planner = subprocess.Popen(nice + [os.path.join(args.bin, "uuv_mission_planner")] + common +
                                   ["--mission", os.path.join(REPO, "configs/missions/demo.yaml"),
                                    "--report", rep["planner"]], stdout=out, stderr=out)
        procs.append(planner)
        t0 = time.time()
        sim = subprocess.Popen([os.path.join(args.bin, "uuv_plant_simulator")] + common +
                               ["--duration", str(args.duration), "--report", rep["sim"], "--arm", "--arm-delay", "1.0"],
                               stdout=out, stderr=out)  # as configs/launch/sim_lockstep.yaml
        procs.append(sim)
        sim.wait(timeout=600)
        wall = time.time() - t0
        try:
            planner.wait(timeout=30)  # its report holds the speed; it ends with the mission
        except subprocess.TimeoutExpired:
            pass  # mission not over (e.g. it lost states under load): terminated below
    finally:
        for p in spin:
            p.kill()
            p.wait()
        for p in procs:
            if p.poll() is None:
                p.terminate()
        for p in procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
    r = {}
    for n, path in rep.items():
        try:
            with open(path) as f:
                r[n] = json.load(f)
        except (OSError, ValueError):
            r[n] = {}
    sim_r = r["sim"]
    steps = int(sim_r.get("steps", 0))
    step = sim_r.get("step_us") or sim_r.get("latency_us") or {}
    rtt = sim_r.get("latency_us") or {}
    write = sim_r.get("state_write_us") or {}
    # CPU per step of each service and in all (2 cores: 2 s of CPU per wall second at most)
    cpu_us = {n: 1e6 * float(r[n].get("cpu_s", 0.0)) / steps if steps else 0.0 for n in rep}
    return {"load": load, "steps": steps, "wall_s": wall, "loadavg_1min": os.getloadavg()[0],
            "plan_waits": int(r["controller"].get("plan_waits", -1)),
            "speed_x": float(r["planner"].get("speed_x", 0.0)),
            "mean_step_us": 1e6 * float(sim_r.get("duration_s", wall)) / steps if steps else 0.0,
            "p50_us": float(step.get("p50", 0.0)), "p99_us": float(step.get("p99", 0.0)),
            "rtt_p50_us": float(rtt.get("p50") or 0.0), "rtt_p99_us": float(rtt.get("p99") or 0.0),
            "write_p99_us": float(write.get("p99") or 0.0), "write_max_us": float(write.get("max") or 0.0),
            "cpu_us_per_step": cpu_us, "cpu_us_per_step_total": sum(cpu_us.values()),
            "plan_wait_total_ms": float(r["controller"].get("plan_wait_total_ms", 0.0)),
            "plan_wait_max_ms": float(r["controller"].get("plan_wait_max_ms", 0.0)),
            "failsafe_commands": sum(v for k, v in r["controller"].get("modes", {}).items() if k.startswith("failsafe")),
            "neutral_steps": int(sim_r.get("neutral_steps", 0))}


def with_floor(args, domain, load, tmp):
    x = run(args, domain, load, tmp)
    f = floor(args, domain, load, tmp) if args.floor else {}
    x["floor_speed_x"] = float(f.get("speed_x", 0.0))
    x["floor_rtt_p50_us"] = float((f.get("latency_us") or {}).get("p50", 0.0))
    return x


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--domain", type=int, default=110)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--duration", type=float, default=52.0,
                    help="simulated seconds per run (the demo needs ~47 with the 1 s arm delay)")
    ap.add_argument("--json", help="write all results here")
    ap.add_argument("--profiles", default=os.path.join(REPO, "configs/dds/profiles.xml"),
                    help="Fast DDS XML profiles (default configs/dds/profiles.xml)")
    ap.add_argument("--nice-monitors", type=int, default=0,
                    help="run the generator and the planner (off the loop's critical path) at this nice value")
    ap.add_argument("--loads", default="quiet,loaded", help="which runs: quiet, loaded or both")
    ap.add_argument("--no-floor", dest="floor", action="store_false",
                    help="skip the bare ping-pong floor (uuv_dds_pingpong --lockstep)")
    args = ap.parse_args()
    loads = [x == "loaded" for x in args.loads.split(",")]
    results = []
    with tempfile.TemporaryDirectory(prefix="uuv-lockstep-bench-") as tmp:
        for load in loads:
            for i in range(args.runs):
                results.append(with_floor(args, args.domain + (1 if load else 0), load, tmp))
                x = results[-1]
                print(f"{'loaded' if load else 'quiet ':6s} run {i + 1}: {x['steps']} steps in {x['wall_s']:.2f} s, "
                      f"speed {x['speed_x']:.1f}x, mean step {x['mean_step_us']:.0f} us, step p50 "
                      f"{x['p50_us']:.0f} us p99 {x['p99_us']:.0f} us, round trip p50 {x['rtt_p50_us']:.0f} us, "
                      f"state write p99 {x['write_p99_us']:.0f} us max {x['write_max_us']:.0f} us, cpu/step "
                      + " ".join(f"{n} {v:.0f}" for n, v in x['cpu_us_per_step'].items())
                      + f" = {x['cpu_us_per_step_total']:.0f} us, plan wait total {x['plan_wait_total_ms']:.0f} ms "
                      f"max {x['plan_wait_max_ms']:.1f} ms, "
                      f"floor (bare round trip) {x['floor_speed_x']:.1f}x p50 {x['floor_rtt_p50_us']:.0f} us, "
                      f"failsafe commands {x['failsafe_commands']}, "
                      f"neutral steps {x['neutral_steps']}, controller plan waits {x['plan_waits']}, "
                      f"load average {x['loadavg_1min']:.2f}", flush=True)
    print("\nlockstep at 100 Hz (median of runs)     speed   mean step   step p50   step p99   cpu/step (all)   floor")
    for load in loads:
        rs = [r for r in results if r["load"] == load]
        med = lambda k: statistics.median(r[k] for r in rs)  # noqa: E731
        print(f"{'2 busy loops' if load else 'quiet':38s} {med('speed_x'):5.1f}x  {med('mean_step_us'):7.0f} us"
              f"  {med('p50_us'):6.0f} us  {med('p99_us'):6.0f} us  {med('cpu_us_per_step_total'):9.0f} us"
              f"   {med('floor_speed_x'):5.1f}x")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
