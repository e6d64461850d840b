#!/usr/bin/env python3
"""Secured vs open stack, in the same run.

  secure_bench.py --bin build/bin [--repo .] [--launches 20] [--open-launches 5]
                  [--standby-trials 10] [--standby-control-trials 5] [--stress-bursts 5]
                  [--seed 1] [--domain 226] [--rt] [--json out.json]

1. Start-up: --launches consecutive SECURED launches of sim.yaml (DDS-Security, a keystore
   made here with uuv_keys) and --open-launches open ones, alternating; each must complete
   its mission (uuv_launch exit 0). Reported: time from launch to the first thrust command
   at the simulator (its report: commands_by_writer.first_ns, same monotonic clock) p50/max.
2. Loop cost from the same launches: state->command latency at the simulator (p50/p99 of
   each run, median over runs) and CPU seconds per service per mission second.
3. Hot standby (--standby-trials per fault): sim_standby.yaml (secured), the primary
   controller gets kill -9 or SIGSTOP (SIGCONT STOP_S = 1 s later) at a seeded random phase of the
   dive. Reported: mission completed, the longest time without a command at the simulator
   (whole run), owner switches, neutral events (active -> neutral by the command watchdog:
   a handover through neutral). --standby-control-trials N: the same faults with the former
   watchdog of one deadline (--command-watchdog 25: the control), and N standby runs without a
   fault (the neutral events the machine's load alone causes).
4. Handshake stress (--stress-bursts B): B times, --stress-participants N secured
   participants (uuv_rogue, one identity) start at the same moment, with multicast discovery
   (Fast DDS' default: announcements on two receive threads) and with the unicast discovery
   uuv::dds uses for secured participants (one thread). Reported per discovery mode: pairs
   authenticated both ways within --stress-seconds, of N(N-1)/2 per burst.
Run it inside a network namespace of its own on a shared machine (ip netns exec hN ...).
"""
import argparse
import json
import os
import random
import re
import signal
import statistics
import subprocess
import sys
import tempfile
import time

try:
    import yaml
except ImportError:
    if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3"):
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    raise

SHORT_MISSION = """name: bench
defaults: {hold: 1.0, tolerance: 0.05, timeout: 20.0}
legs:
  - {depth: 2.0, mode: time-optimal}
"""
STANDBY_MISSION = """name: standby
defaults: {hold: 1.0, tolerance: 0.05, timeout: 30.0}
legs:
  - {depth: 4.0, mode: time-optimal}
  - {depth: 1.0, mode: energy-saving}
"""


def pct(xs, q):
    xs = sorted(xs)
    if not xs:
        return None
    return xs[min(len(xs) - 1, int(round(q * (len(xs) - 1))))]


def make_keystore(bin_dir, repo, work):
    ks = os.path.join(work, "keystore")
    keys = os.path.join(bin_dir, "uuv_keys")
    policy = os.path.join(repo, "configs", "security", "policy.yaml")
    subprocess.run([keys, "init", ks, "--policy", policy], check=True, capture_output=True)
    subprocess.run([keys, "add", ks, "--all"], check=True, capture_output=True)
    return ks


# --rt: the loop's two ends at SCHED_FIFO, as vehicle.yaml / hil.yaml run the vehicle side.
RT_PRIORITY = {"plant_simulator": 85, "controller": 80, "controller_standby": 80}


def make_launch(repo, work, tag, domain, mission_text, keystore, standby, fastdds_log=None, watchdog_ms=None,
                rt=False):
    src = os.path.join(repo, "configs", "launch", "sim_standby.yaml" if standby else "sim.yaml")
    spec = yaml.safe_load(open(src))
    launch_dir = os.path.join(repo, "configs", "launch")
    run_dir = os.path.join(work, tag)
    os.makedirs(run_dir, exist_ok=True)
    mission = os.path.join(run_dir, "mission.yaml")
    with open(mission, "w") as f:
        f.write(mission_text)
    spec["domain_id"] = domain
    spec["vehicle"] = os.path.normpath(os.path.join(launch_dir, spec["vehicle"]))
    spec["profiles"] = os.path.normpath(os.path.join(launch_dir, spec["profiles"]))
    spec["mission"] = mission
    if keystore:
        spec["security"] = keystore
    if fastdds_log:
        spec.setdefault("env", {})["UUV_FASTDDS_LOG"] = fastdds_log
    for s in spec["services"]:
        args = [str(a) for a in s.get("args", [])]
        if s["name"] == "recorder":
            i = args.index("--output-dir")
            args[i + 1] = run_dir
        else:
            args += ["--report", os.path.join(run_dir, s["name"] + ".json")]
        if watchdog_ms and s["name"] == "plant_simulator":
            args += ["--command-watchdog", str(watchdog_ms)]
        if rt and s["name"] in RT_PRIORITY:
            args += ["--rt-priority", str(RT_PRIORITY[s["name"]])]
        s["args"] = args
    path = os.path.join(run_dir, "launch.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(spec, f, sort_keys=False)
    return path, run_dir


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def children_named(root_pid, identity):
    """PIDs below root_pid whose environment has UUV_SECURITY_IDENTITY=identity."""
    out = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/stat") as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            if ppid != root_pid:
                continue
            with open(f"/proc/{pid}/environ", "rb") as f:
                env = f.read().split(b"\0")
            if f"UUV_SECURITY_IDENTITY={identity}".encode() in env:
                out.append(int(pid))
        except (OSError, ValueError, IndexError):
            pass
    return out


AUTH_LINE = re.compile(r"\[(\d\d):(\d\d):(\d\d\.\d+)\].*uuv::dds: '([^']+)' (discovered|authenticated|dropped|refused)"
                       r" participant '([^']*)'")


def handshake_pairs(log_path):
    """From uuv::dds' discovery log in launch.log: per participant pair, seconds from the first
    discovery (either side) to the last 'authenticated' (both sides); pairs never authenticated;
    lease expiries / refusals. A pair at ~1 s needed Fast DDS' handshake resend (500 ms, then
    doubled); a pair never authenticated is a secured pair that never matched."""
    disc, auth, events = {}, {}, []
    try:
        lines = open(log_path, errors="replace").readlines()
    except OSError:
        return {"late": {}, "never": [], "events": []}
    for line in lines:
        m = AUTH_LINE.search(line)
        if not m:
            continue
        t = int(m[1]) * 3600 + int(m[2]) * 60 + float(m[3])
        key = "-".join(sorted((m[4], m[6])))
        if m[5] == "discovered":
            disc[key] = min(disc.get(key, t), t)
        elif m[5] == "authenticated":
            auth[key] = max(auth.get(key, t), t)
        else:
            events.append(f"{m[4]} {m[5]} {m[6]}")
    late = {k: round(auth[k] - disc[k], 2) for k in auth if k in disc and auth[k] - disc[k] > 0.5}
    return {"late": late, "never": sorted(k for k in disc if k not in auth), "events": events}


LOST_LINE = re.compile(r"^\[plant_simulator\s*\] \[(\d\d):(\d\d):(\d\d\.\d+)\].*thrust commands lost")


def neutral_at_fault(log_path, fault_wall, kind):
    """The simulator's 'thrust commands lost' events (active -> neutral by the watchdog) within
    0.5 s after the fault (kill/stop: the handover to the standby) or after the SIGCONT STOP_S
    later (stop: the primary takes the instance back) = handovers through neutral; the others
    are neutral events the load caused elsewhere in the run (log clock: local wall time)."""
    if fault_wall is None:
        return None, None
    day = time.localtime(fault_wall)
    midnight = time.mktime((day.tm_year, day.tm_mon, day.tm_mday, 0, 0, 0, 0, 0, -1))
    windows = [(fault_wall, fault_wall + 0.5)] + ([(fault_wall + STOP_S, fault_wall + STOP_S + 0.5)] if kind == "stop" else [])
    at, other = 0, 0
    try:
        lines = open(log_path, errors="replace").readlines()
    except OSError:
        return None, None
    for line in lines:
        m = LOST_LINE.search(line)
        if not m:
            continue
        t = midnight + int(m[1]) * 3600 + int(m[2]) * 60 + float(m[3])
        if any(lo - 0.05 <= t <= hi for lo, hi in windows):
            at += 1
        else:
            other += 1
    return at, other


# SIGSTOP length: a hang SHORTER than the participant lease (3 s, announcements every 1 s:
# configs/dds/profiles.xml). A secured primary frozen past its lease is dropped by its peers,
# which then cannot authenticate it again (Fast DDS 2.9.1 keeps the old handshake on the frozen
# side and discards their new requests): it comes back owning the command instance without
# setpoints (README: Security, hot standby).
STOP_S = 1.0


def run_once(bin_dir, launch, run_dir, timeout_s, fault=None, stop_s=STOP_S):
    """fault: (kind 'kill'|'stop', delay after the first command [s]); stop: SIGCONT stop_s later.
    Returns a result dict."""
    t0 = time.monotonic_ns()
    log = open(os.path.join(run_dir, "launch.log"), "w")
    env = {k: v for k, v in os.environ.items() if not k.startswith("UUV_")}  # security only from the launch file
    p = subprocess.Popen([os.path.join(bin_dir, "uuv_launch"), launch, "--bin-dir", bin_dir],
                         stdout=log, stderr=subprocess.STDOUT, start_new_session=True, env=env)
    fault_done, fault_wall = None, None
    try:
        if fault:
            kind, delay = fault
            # The simulator's report is written at exit only: time the fault from the launch
            # plus the start-up allowance (first command typically < 5 s).
            deadline = time.monotonic() + timeout_s
            t_fault = time.monotonic() + 5.0 + delay
            while time.monotonic() < t_fault and p.poll() is None:
                time.sleep(0.02)
            pids = children_named(p.pid, "controller")
            if pids and p.poll() is None:
                fault_wall = time.time()
                if kind == "kill":
                    os.kill(pids[0], signal.SIGKILL)
                else:
                    os.kill(pids[0], signal.SIGSTOP)
                    time.sleep(stop_s)
                    os.kill(pids[0], signal.SIGCONT)
                fault_done = kind
            rc = p.wait(timeout=max(1.0, deadline - time.monotonic()))
        else:
            rc = p.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGTERM)
        try:
            rc = p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            rc = p.wait()
        rc = rc if rc else -1
        rc = "timeout"
    finally:
        log.close()
    sim = read_json(os.path.join(run_dir, "plant_simulator.json")) or {}
    cbw = sim.get("commands_by_writer") or {}
    first = cbw.get("first_ns")
    res = {"rc": rc, "ok": rc == 0,
           "first_command_s": (first - t0) / 1e9 if first else None,
           "latency_us": sim.get("latency_us"),
           "max_gap_ms": cbw.get("max_gap_ms"), "switches": cbw.get("switches"),
           "writers": cbw.get("writers"), "neutral_events": sim.get("neutral_events"),
           "fault": fault_done, "cpu": {},
           "neutral_at_fault": None, "neutral_elsewhere": None,
           "handshake": handshake_pairs(os.path.join(run_dir, "launch.log"))}
    if fault_done:
        res["neutral_at_fault"], res["neutral_elsewhere"] = neutral_at_fault(
            os.path.join(run_dir, "launch.log"), fault_wall, fault_done)
    for name in ("mission_planner", "trajectory_generator", "controller", "controller_standby", "plant_simulator"):
        r = read_json(os.path.join(run_dir, name + ".json"))
        if r and r.get("duration_s"):
            res["cpu"][name] = r.get("cpu_s", 0.0) / r["duration_s"]
    return res


STRESS_AUTH = re.compile(r"uuv::dds: '([^']+)' authenticated participant '([^']*)'")


def stress_burst(bin_dir, repo, ks, domain, n, seconds, discovery, work, tag, fastdds_log=None):
    """N secured participants started together; returns (pairs authenticated both ways, pairs)."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("UUV_")}
    env.update({"UUV_SECURITY": ks, "UUV_SECURITY_IDENTITY": "controller", "UUV_DDS_DISCOVERY": discovery})
    if fastdds_log:
        env["UUV_FASTDDS_LOG"] = fastdds_log
    log_path = os.path.join(work, f"stress_{tag}.log")
    procs = []
    with open(log_path, "w") as log:
        for i in range(n):
            procs.append(subprocess.Popen(
                [os.path.join(bin_dir, "uuv_rogue"), "--domain", str(domain), "--vehicle-id", "stress",
                 "--profiles", os.path.join(repo, "configs", "dds", "profiles.xml"), "--rate", "10",
                 "--duration", str(seconds), "--name", f"p{i:02d}"],
                env=env, stdout=log, stderr=subprocess.STDOUT))
        for p in procs:
            try:
                p.wait(timeout=seconds + 30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
    seen = set()
    for line in open(log_path, errors="replace"):
        m = STRESS_AUTH.search(line)
        if m:
            seen.add((m[1], m[2]))
    names = [f"p{i:02d}" for i in range(n)]
    both = sum(1 for i, a in enumerate(names) for b in names[i + 1:] if (a, b) in seen and (b, a) in seen)
    return both, n * (n - 1) // 2


def summarize(runs, secured=True):
    ok = [r for r in runs if r["ok"]]
    firsts = [r["first_command_s"] for r in runs if r["first_command_s"] is not None]
    p50s = [r["latency_us"]["p50"] for r in ok if r.get("latency_us")]
    p99s = [r["latency_us"]["p99"] for r in ok if r.get("latency_us")]
    cpu = {}
    for r in ok:
        for k, v in r["cpu"].items():
            cpu.setdefault(k, []).append(v)
    hs = {"handshake_resent_runs": sum(1 for r in runs if r["handshake"]["late"]),
          "pair_never_authenticated_runs": sum(1 for r in runs if r["handshake"]["never"])} if secured else {}
    return {"launches": len(runs), "completed": len(ok), **hs,
            "neutral_events": sum((r["neutral_events"] or 0) for r in runs),
            "first_command_s": {"p50": pct(firsts, 0.5), "max": max(firsts) if firsts else None},
            "latency_us": {"p50": statistics.median(p50s) if p50s else None,
                           "p99": statistics.median(p99s) if p99s else None},
            "cpu_per_s": {k: statistics.mean(v) for k, v in cpu.items()}}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--repo", default=".")
    ap.add_argument("--launches", type=int, default=20, help="secured launches (default 20)")
    ap.add_argument("--open-launches", type=int, default=5, help="open launches, the baseline (default 5)")
    ap.add_argument("--standby-trials", type=int, default=0, help="hot-standby trials per fault kind")
    ap.add_argument("--standby-control-trials", type=int, default=0,
                    help="the same faults with the former watchdog (--command-watchdog = one deadline, 25 ms), and "
                         "as many standby runs without a fault (neutral events the load alone causes)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--domain", type=int, default=226)
    ap.add_argument("--timeout", type=float, default=120.0, help="per launch [s]")
    ap.add_argument("--work", help="directory for keystore, launch files, reports (default: a temp dir)")
    ap.add_argument("--fastdds-log", choices=("warning", "info"), help="Fast DDS' own log in every service")
    ap.add_argument("--stress-bursts", type=int, default=0, help="handshake stress bursts per discovery mode")
    ap.add_argument("--stress-participants", type=int, default=10)
    ap.add_argument("--stress-seconds", type=float, default=8.0)
    ap.add_argument("--rt", action="store_true",
                    help="secured and open: the simulator and the controller at SCHED_FIFO (--rt-priority "
                         "85 / 80, as the vehicle side runs), the topside at normal priority")
    ap.add_argument("--json")
    a = ap.parse_args()
    bin_dir, repo = os.path.abspath(a.bin), os.path.abspath(a.repo)
    work = a.work or tempfile.mkdtemp(prefix="uuv_secure_bench_")
    os.makedirs(work, exist_ok=True)
    ks = make_keystore(bin_dir, repo, work)
    runs = {"secured": [], "open": []}
    order = []
    for i in range(max(a.launches, a.open_launches)):
        if i < a.launches:
            order.append(("secured", i))
        if i < a.open_launches:
            order.append(("open", i))
    for mode, i in order:
        launch, run_dir = make_launch(repo, work, f"{mode}_{i:02d}", a.domain, SHORT_MISSION,
                                      ks if mode == "secured" else None, False, a.fastdds_log, rt=a.rt)
        r = run_once(bin_dir, launch, run_dir, a.timeout)
        runs[mode].append(r)
        lat = r["latency_us"] or {}
        print(f"{mode:8} {i:2d}: {'completed' if r['ok'] else 'FAILED rc=' + str(r['rc'])}, first command "
              f"{r['first_command_s'] if r['first_command_s'] is None else round(r['first_command_s'], 2)} s, "
              f"latency p50 {lat.get('p50')} p99 {lat.get('p99')} us", flush=True)
        hs = r["handshake"]
        if mode == "secured" and (hs["late"] or hs["never"] or hs["events"]):
            print(f"          handshake: resent {hs['late']}, never authenticated {hs['never']}, {hs['events']}",
                  flush=True)
    out = {"secured": summarize(runs["secured"]), "open": summarize(runs["open"], secured=False), "runs": runs}
    s, o = out["secured"], out["open"]
    if s["latency_us"]["p99"] and o["latency_us"]["p99"]:
        out["p99_ratio"] = s["latency_us"]["p99"] / o["latency_us"]["p99"]
        out["p50_ratio"] = s["latency_us"]["p50"] / o["latency_us"]["p50"]
    rng = random.Random(a.seed)
    standby = []
    plan = [(kind, None, i) for kind in ("kill", "stop") for i in range(a.standby_trials)]
    plan += [(kind, 25, i) for kind in ("kill", "stop") for i in range(a.standby_control_trials)]
    plan += [(None, None, i) for i in range(a.standby_control_trials)]
    for kind, wd, i in plan:
        delay = rng.uniform(0.5, 8.0)
        tag = f"standby_{kind or 'nofault'}{'_wd' + str(wd) if wd else ''}_{i:02d}"
        launch, run_dir = make_launch(repo, work, tag, a.domain, STANDBY_MISSION, ks, True, watchdog_ms=wd)
        r = run_once(bin_dir, launch, run_dir, a.timeout, fault=(kind, delay) if kind else None)
        r.update({"phase_s": delay, "kind": kind or "none", "watchdog_ms": wd or "default"})
        standby.append(r)
        print(f"standby {r['kind']:4} watchdog {r['watchdog_ms']} {i:2d} at +{delay:.2f} s: "
              f"{'completed' if r['ok'] else 'FAILED rc=' + str(r['rc'])}, longest gap {r['max_gap_ms']} ms, "
              f"switches {r['switches']}, neutral events {r['neutral_events']} (at the handover "
              f"{r['neutral_at_fault']}, elsewhere {r['neutral_elsewhere']})", flush=True)
    if standby:
        groups = {}
        for x in standby:
            groups.setdefault(f"{x['kind']} watchdog {x['watchdog_ms']}", []).append(x)
        out["standby"] = {
            k: {"trials": len(v), "completed": sum(x["ok"] for x in v),
                "max_gap_ms": max((x["max_gap_ms"] or 0) for x in v),
                "trials_with_neutral": sum(1 for x in v if x["neutral_events"]),
                "handovers_through_neutral": sum(1 for x in v if x["neutral_at_fault"]),
                "neutral_events_elsewhere": sum((x["neutral_elsewhere"] or 0) for x in v),
                "neutral_events": sum((x["neutral_events"] or 0) for x in v)}
            for k, v in groups.items()}
        out["standby_runs"] = standby
    if a.stress_bursts:
        out["stress"] = {}
        for discovery in ("multicast", "unicast"):
            bursts = []
            for i in range(a.stress_bursts):
                both, pairs = stress_burst(bin_dir, repo, ks, a.domain, a.stress_participants, a.stress_seconds,
                                           discovery, work, f"{discovery}_{i:02d}", a.fastdds_log)
                bursts.append(both)
                print(f"stress {discovery:9} {i:2d}: {both}/{pairs} pairs authenticated", flush=True)
            pairs = a.stress_participants * (a.stress_participants - 1) // 2
            out["stress"][discovery] = {"bursts": len(bursts), "pairs_per_burst": pairs,
                                        "bursts_all_authenticated": sum(b == pairs for b in bursts),
                                        "pairs_missing": sum(pairs - b for b in bursts)}
    print("summary:", json.dumps({k: v for k, v in out.items() if k not in ("runs", "standby_runs")}, indent=1))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)
    bad = s["completed"] < s["launches"] or o["completed"] < o["launches"]
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
