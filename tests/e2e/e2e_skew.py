#!/usr/bin/env python3
"""Skewed clocks across hosts (ctest e2e_skew_*): the two-namespace setup of
e2e_multihost.py (vehicle: plant simulator + controller; topside: trajectory generator +
mission planner, UDP only) with the topside's wall clock offset by --offset seconds
(libfaketime, Debian `faketime`: FAKETIME=+0.5 / -0.5, monotonic clock left alone).

Decision (README: Clocks across hosts): the stack needs the hosts' wall clocks to agree to
well within the guard's time windows (stale: older than 500 ms; future: more than 100 ms
ahead, setpoints plus their lead). A setpoint says which instant it is valid FOR on the
generator's clock; the controller evaluates it on its own, so an offset shifts the reference
in time (0.5 s at 1 m/s is 0.5 m) and cannot be told from a real delay without a clock
synchronisation protocol. So the stack does not try to compensate: it REFUSES the skewed
samples (the guard's stale/future rules, counted per reason in every report) and says why
(every such rejection message gives stamp - reception time and names clock skew, once a
second per input). Measured at +/-0.5 s: the topside's generator and planner reject every
vehicle state (+0.5: stale, -0.5: future), the generator cannot plan the goal, the vehicle
stays where it is, and the planner fails the mission after its answer timeout (30 s) —
it never dives on a shifted reference. Checked on data:

  * the mission does not complete (planner exit != 0, report outcome not completed);
  * the skew was detected where the clocks meet: the vehicle's controller rejected the
    topside's setpoints, or the topside rejected the vehicle's states, as stale/future
    (rejected_inputs in the JSON reports), and a rejection message names the clock skew;
  * the topside generator refused every vehicle state it received (none gets through by a
    state stamped ahead of the simulator's clock);
  * the vehicle never dived on a skewed reference: the simulated depth stays within 0.5 m
    of its start;
  * with --offset 0 (the control case, same setup) the mission completes, no stale/future
    rejection.

Requires root, `ip netns` and faketime; otherwise exits 77 (ctest SKIP_RETURN_CODE).

  python3 e2e_skew.py CASE --bin BUILD/bin --repo REPO --domain N [--keep DIR]
  CASE: ahead (+0.5 s) | behind (-0.5 s) | synced (0 s, control)
"""
import argparse
import json
import os
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import e2e_multihost as mh  # noqa: E402
from e2e import Failure, check, mission  # noqa: E402

SKIP = 77
OFFSETS = {"ahead": 0.5, "behind": -0.5, "synced": 0.0}
LIBFAKETIME = ["/usr/lib/x86_64-linux-gnu/faketime/libfaketimeMT.so.1",
               "/usr/lib/x86_64-linux-gnu/faketime/libfaketime.so.1"]


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def rejected(rep, topic, reasons=("stale", "future")):
    r = (rep.get("rejected_inputs") or {}).get(topic) or {}
    return sum(int(r.get(k, 0)) for k in reasons)


def run(args, tmp, offset):
    lib = next((p for p in LIBFAKETIME if os.path.exists(p)), None)
    net = mh.Net(args.domain)
    s = None
    try:
        net.create()
        profiles = {net.ns_vehicle: mh.udp_profiles(args.repo, tmp, "vehicle", net.ip_vehicle),
                    net.ns_topside: mh.udp_profiles(args.repo, tmp, "topside", net.ip_topside)}
        s = mh.NsStack(args, tmp, net, profiles, {}, rate=100, deadline_periods=10.0)
        V, T = net.ns_vehicle, net.ns_topside
        m = mission(tmp, [{"depth": 6.0, "mode": "time-optimal", "hold": 1.0, "timeout": 10}])
        rep = {n: os.path.join(tmp, n + ".json") for n in
               ("plant_simulator", "controller", "trajectory_generator", "mission_planner")}
        trace = os.path.join(tmp, "sim.csv")
        s.start_in(V, "plant_simulator", "uuv_plant_simulator",
                   ["--arm", "--arm-delay", "0.5", "--trace", trace, "--report", rep["plant_simulator"]])
        s.start_in(V, "controller", "uuv_controller", ["--report", rep["controller"]])
        # The topside: its wall clock offset (FAKETIME) for both services; monotonic untouched.
        s.env = {"LD_PRELOAD": lib, "FAKETIME": f"{offset:+g}", "DONT_FAKE_MONOTONIC": "1"} if offset else {}
        s.start_in(T, "trajectory_generator", "uuv_trajectory_generator", ["--report", rep["trajectory_generator"]])
        s.start_in(T, "mission_planner", "uuv_mission_planner",
                   ["--mission", m, "--report", rep["mission_planner"], "--arm-timeout", "30"])
        rc = s.wait("mission_planner", 120)
        s.stop_all()
        r = {n: load(p) for n, p in rep.items()}
        logs = {n: s.log(n) for n in s.procs}
        print(f"  planner exit {rc}, outcome {r['mission_planner'].get('outcome')!r}, failure "
              f"{r['mission_planner'].get('failure')!r}")
        for n in ("controller", "trajectory_generator", "mission_planner"):
            print(f"  {n} rejected_inputs: {r[n].get('rejected_inputs')}")
        skew_lines = [l for n, t in logs.items() for l in t.splitlines() if "clock" in l and "rejected" in l]
        for l in skew_lines[:4]:
            print("   ", l.strip()[:300])
        zs = []
        with open(trace) as f:
            next(f)
            for line in f:
                c = line.split(",")
                if len(c) >= 7:
                    zs.append(float(c[2]))
        z0 = zs[0] if zs else 0.0
        dz = max((abs(z - z0) for z in zs), default=0.0)
        if offset == 0:
            check(rc == 0, f"clocks in sync: the mission completes (exit {rc})")
            check(rejected(r["controller"], "uuv/depth_setpoint") == 0 and
                  rejected(r["trajectory_generator"], "uuv/vehicle_state") == 0,
                  "no stale/future rejection with synchronised clocks")
            return
        check(rc != 0 and r["mission_planner"].get("outcome") != "completed",
              f"topside clock {offset:+g} s: the mission is refused, not flown (planner exit {rc}, "
              f"outcome {r['mission_planner'].get('outcome')!r})")
        n_veh = rejected(r["controller"], "uuv/depth_setpoint")
        n_top = rejected(r["trajectory_generator"], "uuv/vehicle_state") + \
            rejected(r["mission_planner"], "uuv/vehicle_state")
        check(n_veh + n_top > 0, f"the skew is detected where the clocks meet: the vehicle's controller refused "
                                 f"{n_veh} setpoints, the topside refused {n_top} states as stale/future")
        # Every state is off by the skew, so the topside accepts none: one accepted state means a
        # state went out stamped ahead of the simulator's clock (the bug this case caught once:
        # the realtime loop's rate grid and its stamps disagreed by up to a period).
        n_states = int(r["trajectory_generator"].get("states", 0))
        n_rej = rejected(r["trajectory_generator"], "uuv/vehicle_state")
        check(n_states > 0 and n_rej == n_states,
              f"the topside generator refused every vehicle state it received ({n_rej} of {n_states})")
        check(len(skew_lines) > 0, "a rejection message names the clock skew")
        check(dz < 0.5, f"the vehicle did not dive on a skewed reference (max |z - z0| = {dz:.3f} m)")
    finally:
        if s is not None:
            s.stop_all()
        net.remove()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=sorted(OFFSETS))
    ap.add_argument("--bin", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--keep")
    args = ap.parse_args()
    why = mh.can_run()
    if why is None and not any(os.path.exists(p) for p in LIBFAKETIME):
        why = "libfaketime not found (Debian package faketime)"
    if why:
        print(f"SKIPPED: {why}")
        return SKIP
    tmp = args.keep or tempfile.mkdtemp(prefix=f"uuv-skew-{args.case}-")
    os.makedirs(tmp, exist_ok=True)
    print(f"case {args.case}: topside clock offset {OFFSETS[args.case]:+g} s, files in {tmp}")
    try:
        run(args, tmp, OFFSETS[args.case])
    except Failure as e:
        print("FAIL:", e)
        print(f"files kept in {tmp}")
        return 1
    if not args.keep:
        shutil.rmtree(tmp, ignore_errors=True)
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
