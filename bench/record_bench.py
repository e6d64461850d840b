#!/usr/bin/env python3
"""Recorder benchmark (`make bench`): uuv_bag record beside the 100 Hz stack.

Runs the stack of bench/loop_bench.py (its stack(): simulator, driver, controller, generator,
mission planner on a long descent, realtime) for --duration seconds, alternately without
and with `uuv_bag record` on the same domain (--order, default off,on,off,on: machine noise
shows as the spread between runs of one kind). Reports per run the state->command latency at
the simulator (p50 / p99 / max, its --report latency_us), and for the runs with the recorder
its throughput (messages/s and MB/s written, over the recording's span of log times), CPU
share, resident memory, reception lag, what DDS reported lost, and whether the file holds
every message: per periodic topic the count and seq range in the file against what the
service reported it published (a writer's samples before the recorder matched it are the
only ones that may be missing, at the start). Summary: median p99 recording vs not, and
their ratio.

  python3 bench/record_bench.py --bin build/bin --repo . [--duration 20] [--order off,on,off,on]
                                [--rt auto|on|off] [--json OUT]
"""
import argparse
import csv
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "tests", "e2e"))
import loop_bench  # noqa: E402

RATE = 100
DOMAIN = {"off": 93, "on": 103}
# SCHED_FIFO priority of the recorder with --rt: below every service of loop_bench's (the
# recorder must never delay the control path), above normal processes.
RECORDER_RT_PRIORITY = 40
# Periodic topics: (topic, service whose --report counts what it published, report key, +n,
# report key of seqs it assigned but did not publish). The simulator publishes state 0 and
# one state per step (seq = k + 1); the controller publishes one setpoint observation per
# state it answers.
PUBLISHED = [("uuv/vehicle_state", "plant_simulator", "steps", 1, None),
             ("uuv/depth_setpoint", "controller", "setpoints", 0, None),
             ("uuv/thrust_command", "controller", "commands", 0, None)]


def start_recorder(args, out, report, domain, log_path):
    """uuv_bag record on the stack's domain with the stack's common options (those of
    e2e.Stack.common, subcommand first); returns once it records."""
    profiles = os.path.join(args.repo, "configs/dds/profiles.xml")
    cmd = [os.path.join(args.bin, "uuv_bag"), "record", "-o", out, "--report", report,
           "--domain", str(domain), "--vehicle-id", "e2e-1", "--profiles", profiles,
           "--clock", "realtime", "--rate", str(RATE), "--deadline-periods", "2.5"]
    if args.rt:
        cmd = ["chrt", "-f", str(RECORDER_RT_PRIORITY)] + cmd
    log = open(log_path, "ab", buffering=0)
    p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                         start_new_session=True,
                         env=dict(os.environ, FASTRTPS_DEFAULT_PROFILES_FILE=profiles))
    end = time.time() + 30
    while time.time() < end:
        with open(log_path, errors="replace") as f:
            if "recording" in f.read():
                return p
        if p.poll() is not None:
            break
        time.sleep(0.05)
    stop_recorder(p)
    raise RuntimeError(f"uuv_bag record did not start (see {log_path})")


def stop_recorder(p):
    if p.poll() is None:
        try:
            os.killpg(p.pid, signal.SIGTERM)
        except ProcessLookupError:
            pass
    try:
        return p.wait(timeout=30)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        return p.wait()


def file_check(args, rec, reports, lost, tmp):
    """Per periodic topic: messages in the file, their seq range, gaps inside it, what the
    publishing service reported, and what DDS reported lost to the recorder."""
    out = {}
    for topic, service, key, extra, unpublished_key in PUBLISHED:
        path = os.path.join(tmp, topic.replace("/", "_") + ".csv")
        subprocess.run([os.path.join(args.bin, "uuv_bag"), "export", rec, "--topic", topic, "--csv", path],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=120)
        with open(path) as f:
            seqs = [int(r["seq"]) for r in csv.DictReader(f)]
        first, last = (min(seqs), max(seqs)) if seqs else (0, 0)
        distinct = len(set(seqs))
        rep = reports.get(service, {})
        published = rep.get(key)
        if published is not None:
            published += extra
        unpublished = rep.get(unpublished_key, 0) if unpublished_key else 0
        gaps = (last - first + 1 - distinct) if seqs else 0
        out[topic] = {"in_file": len(seqs), "first_seq": first, "last_seq": last, "gaps": gaps,
                      "not_published": unpublished, "gaps_unexplained": max(0, gaps - unpublished),
                      "duplicates": len(seqs) - distinct, "published": published,
                      "missing_before_match": first - 1 if seqs else None,
                      "missing_at_end": (published + unpublished - last) if (seqs and published is not None)
                      else None,
                      "dds_lost": lost.get(topic, 0)}
    return out


def run_once(args, kind, index, tmp_root):
    tmp = os.path.join(tmp_root, f"{index}_{kind}")
    os.makedirs(tmp)
    domain = DOMAIN[kind]
    ns = argparse.Namespace(bin=args.bin, repo=args.repo, rt=args.rt)
    result = {"kind": kind, "domain": domain}
    rec = os.path.join(tmp, "bench.mcap")
    rec_report = os.path.join(tmp, "record.json")
    recorder = None
    try:
        if kind == "on":
            recorder = start_recorder(args, rec, rec_report, domain, os.path.join(tmp, "recorder.log"))
        reports = loop_bench.stack(ns, RATE, args.duration, tmp, domain)
    finally:
        if recorder is not None:
            result["recorder_exit"] = stop_recorder(recorder)
    result["services"] = reports
    result["latency_us"] = reports.get("plant_simulator", {}).get("latency_us", {})
    if kind == "on":
        try:
            with open(rec_report) as f:
                result["recorder"] = json.load(f)
            result["file"] = file_check(args, rec, reports, result["recorder"].get("samples_lost_per_topic", {}), tmp)
        except (OSError, ValueError, subprocess.SubprocessError) as e:
            result["recorder"] = {"error": str(e)}
    return result


def fmt_us(lat, key):
    v = lat.get(key)
    return f"{v:9.1f}" if isinstance(v, (int, float)) else f"{'-':>9s}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--duration", type=float, default=20.0, help="seconds of stack per run")
    ap.add_argument("--order", default="off,on,off,on", help="runs without (off) / with (on) the recorder")
    ap.add_argument("--rt", choices=("auto", "on", "off"), default="auto",
                    help="SCHED_FIFO as loop_bench.py (auto = on as root); the recorder gets priority "
                         f"{RECORDER_RT_PRIORITY}, below every service")
    ap.add_argument("--json", help="write all results here")
    args = ap.parse_args()
    order = [k.strip() for k in args.order.split(",") if k.strip()]
    if not order or any(k not in DOMAIN for k in order):
        ap.error("--order: a comma-separated list of off / on")
    args.rt = (args.rt == "on" or (args.rt == "auto" and os.geteuid() == 0)) and hasattr(loop_bench, "rt_args")
    print(f"recorder benchmark: {RATE} Hz stack, {args.duration:g} s per run, runs {','.join(order)}, "
          f"scheduling {'SCHED_FIFO (recorder ' + str(RECORDER_RT_PRIORITY) + ')' if args.rt else 'normal'}",
          flush=True)
    tmp_root = tempfile.mkdtemp(prefix="uuv-record-bench-")
    runs = []
    for i, kind in enumerate(order):
        print(f"--- run {i + 1}/{len(order)}: recorder {kind} (domain {DOMAIN[kind]}) ---", flush=True)
        runs.append(run_once(args, kind, i + 1, tmp_root))
        lat = runs[-1]["latency_us"]
        print(f"state->cmd p50 {fmt_us(lat, 'p50')} us  p99 {fmt_us(lat, 'p99')} us  max {fmt_us(lat, 'max')} us"
              f"  ({lat.get('count', 0)} samples)", flush=True)

    ok = True
    print("\nrun  recorder  p50 [us]  p99 [us]  max [us]   msgs/s   MB/s   cpu %  rss MB  lag mean/max [ms]  dropped")
    for i, r in enumerate(runs):
        lat = r["latency_us"]
        line = f"{i + 1:3d}  {r['kind']:8s} {fmt_us(lat, 'p50')} {fmt_us(lat, 'p99')} {fmt_us(lat, 'max')}"
        rep = r.get("recorder")
        if rep and "messages" in rep:
            span = rep.get("log_span_s") or rep.get("duration_s") or 1e-9
            rep["span_messages_per_s"] = rep["messages"] / span
            rep["span_mb_per_s"] = rep["bytes_written"] / 1e6 / span
            cpu = 100.0 * rep["cpu_s"] / max(rep["duration_s"], 1e-9)
            lag = rep.get("reception_lag_ms", {})
            line += (f" {rep['span_messages_per_s']:8.0f} {rep['span_mb_per_s']:6.3f} {cpu:7.2f} "
                     f"{rep['rss_bytes'] / 1e6:7.1f}  {lag.get('mean', 0):7.2f} / {lag.get('max', 0):7.2f}"
                     f"   {rep.get('messages_dropped', rep.get('samples_lost', '?'))}")
        elif rep:
            line += f"   recorder: {rep.get('error')}"
            ok = False
        print(line)
    for i, r in enumerate(runs):
        if "file" not in r:
            continue
        print(f"\nrun {i + 1}: file holds (topic: in file, seq first..last, gaps in it, published by the service)")
        for topic, c in r["file"].items():
            print(f"  {topic:20s} {c['in_file']:6d}  {c['first_seq']}..{c['last_seq']}  gaps {c['gaps']}"
                  f" ({c['not_published']} never published)"
                  f"  published {c['published']}  (missing before the match {c['missing_before_match']},"
                  f" at the end {c['missing_at_end']}; DDS-reported lost {c['dds_lost']})")
            # A reader that matches a writer mid-stream may count the samples announced before
            # the match as lost: only a loss beyond those is one.
            ok &= c["gaps_unexplained"] == 0 and c["in_file"] > 0 and c["dds_lost"] <= (c["missing_before_match"] or 0)
        rep = r["recorder"]
        periodic = sum(c["dds_lost"] for c in r["file"].values())
        print(f"  {rep['messages']} messages, {rep['bytes_written']} bytes ({rep['compression']}), "
              f"{rep['payload_bytes']} bytes of payload; DDS-reported lost {rep.get('samples_lost')}, "
              f"serialize failures {rep.get('serialize_failures')}, clamped log times {rep.get('log_time_clamped')}")
        ok &= rep.get("samples_lost", 0) == periodic and rep.get("serialize_failures", 1) == 0

    p99 = {k: [r["latency_us"]["p99"] for r in runs if r["kind"] == k and "p99" in r["latency_us"]]
           for k in ("off", "on")}
    summary = {"p99_us": p99}
    if p99["off"] and p99["on"]:
        med_off, med_on = statistics.median(p99["off"]), statistics.median(p99["on"])
        summary.update({"p99_median_off_us": med_off, "p99_median_on_us": med_on,
                        "p99_ratio_on_off": med_on / med_off})
        print(f"\np99 state->cmd: recording {med_on:.1f} us vs not {med_off:.1f} us (median of "
              f"{len(p99['on'])} / {len(p99['off'])} runs): ratio {med_on / med_off:.2f}  "
              f"(runs: off {', '.join(f'{v:.0f}' for v in p99['off'])}; on {', '.join(f'{v:.0f}' for v in p99['on'])})")
    on_reps = [r["recorder"] for r in runs if r.get("recorder", {}).get("messages")]
    if on_reps:
        summary["recorder_messages_per_s"] = statistics.median(r["span_messages_per_s"] for r in on_reps)
        summary["recorder_mb_per_s"] = statistics.median(r["span_mb_per_s"] for r in on_reps)
        print(f"recorder: {summary['recorder_messages_per_s']:.0f} messages/s, "
              f"{summary['recorder_mb_per_s']:.3f} MB/s written (median over {len(on_reps)} runs)")
    print("recording complete (no gap, nothing lost after the recorder matched a writer):",
          "yes" if ok else "NO (see above)")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"rate_hz": RATE, "duration_s": args.duration, "rt": args.rt, "runs": runs,
                       "summary": summary, "complete": ok}, f, indent=1)
    subprocess.run(["rm", "-rf", tmp_root])
    return 0


if __name__ == "__main__":
    sys.exit(main())
