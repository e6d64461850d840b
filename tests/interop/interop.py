#!/usr/bin/env python3
"""Interoperability of the stack (Fast DDS 2.9) with a foreign DDS implementation.

  python3 interop.py CASE --bin BUILD/bin --repo REPO --domain N [--keep DIR]
                     [--client PATH] [--trace {finest,config,none}]

Cases (tests/interop/CMakeLists.txt, domains 160-179):
  cyclone_goal  the stack (simulator, thruster driver, controller, trajectory generator) and
                uuv_cyclone_client (Eclipse Cyclone DDS 0.10, types from idl/ via idlc): its
                DepthGoal is REACHED, it received finite VehicleState and ThrustCommand
                samples of its vehicle only, the vehicle is at the target depth, and Cyclone's
                trace shows no discovery data it rejected.

--client: the client binary (default BIN/uuv_cyclone_client); with --bin pointing to another
build this runs the same client against those services (e.g. a build whose endpoints announce
Fast DDS type information: the case fails with "no match" and the trace says why).
--trace: Cyclone trace verbosity written to cyclone_trace.log in the case directory (default
finest; kept with the logs when the case fails).
--cyclone-uri: the client's CYCLONEDDS_URI instead of the generated cyclone.xml (then the
trace check only sees what that configuration writes to cyclone_trace.log).
"""
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "e2e"))
from e2e import Failure, Stack, check, run_cases  # noqa: E402

CASES = {}


def case(fn):
    CASES[fn.__name__] = fn
    return fn


def cyclone_config(tmp, verbosity):
    """CYCLONEDDS_URI for one computer. The stack's profiles are UDPv4 only and Cyclone cannot
    use Fast DDS shared memory, so the two meet over UDP. Cyclone chooses its interface itself:
    on a normal host the first non-loopback one (the stack announces that address too), in a
    network namespace with only lo that lo (multicast on, route 224.0.0.0/4 dev lo). Pinning
    Cyclone to lo breaks the normal host: the stack's participants announce only their
    non-loopback addresses, which Cyclone then drops ("no unicast address"). The 127.0.0.1
    peer makes discovery independent of multicast: Cyclone also unicasts its participant
    announcements to the RTPS well-known ports of participant indices 0-9 on this host."""
    trace = os.path.join(tmp, "cyclone_trace.log")
    tracing = ""
    if verbosity != "none":
        tracing = (f"<Tracing><Verbosity>{verbosity}</Verbosity>"
                   f"<OutputFile>{trace}</OutputFile></Tracing>")
    xml = f"""<?xml version="1.0" encoding="UTF-8" ?>
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <Discovery>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
    {tracing}
  </Domain>
</CycloneDDS>
"""
    path = os.path.join(tmp, "cyclone.xml")
    with open(path, "w") as f:
        f.write(xml)
    return "file://" + path, trace


# Cyclone's messages when it refuses a peer's discovery data (Fast DDS 2.9 type information).
REJECTION_MARKERS = ("invalid parameter list", "Invalid PublicationBuiltinTopicData",
                     "Invalid SubscriptionBuiltinTopicData")


def trace_lines(path, markers, limit=6):
    found = []
    if not os.path.exists(path):
        return found
    with open(path, errors="replace") as f:
        for line in f:
            if any(m in line for m in markers):
                found.append(line.rstrip()[:300])
                if len(found) >= limit:
                    break
    return found


@case
def cyclone_goal(args, tmp):
    """A Cyclone DDS program sends a goal to the Fast DDS stack, sees it REACHED, and reads
    the vehicle's states and thrust commands."""
    vehicle = "cyclone-1"
    depth = 2.0
    s = Stack(args, tmp)
    client = args.client or os.path.join(args.bin, "uuv_cyclone_client")
    uri, trace = cyclone_config(tmp, args.trace or "finest")
    if args.cyclone_uri:
        uri = args.cyclone_uri
    summary_path = os.path.join(tmp, "client.json")
    try:
        # The services of configs/launch/sim.yaml without the planner (the client is the
        # planner here) and the recorder.
        s.start("plant_simulator", "uuv_plant_simulator", ["--arm", "--arm-delay", "0.2"], vehicle_id=vehicle)
        s.start("controller", "uuv_controller", vehicle_id=vehicle)
        s.start("trajectory_generator", "uuv_trajectory_generator", vehicle_id=vehicle)
        cmd = [client, "--domain", str(args.domain), "--vehicle-id", vehicle, "--depth", str(depth),
               "--match-timeout", "30", "--timeout", "90", "--min-samples", "50",
               "--output", summary_path]
        print(f"  running {' '.join(cmd)} (CYCLONEDDS_URI={uri})")
        env = dict(os.environ, CYCLONEDDS_URI=uri)
        try:
            p = subprocess.run(cmd, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, timeout=150, text=True)
        except subprocess.TimeoutExpired:
            raise Failure("uuv_cyclone_client did not finish within 150 s")
        print("\n".join("    [client] " + l for l in p.stdout.splitlines()))
        for name in s.procs:
            check(s.procs[name].poll() is None, f"{name} still running after the client")
    finally:
        s.stop_all()
    rejected = trace_lines(trace, REJECTION_MARKERS)
    for line in rejected:
        print("    [cyclone trace] " + line)
    check(os.path.exists(summary_path), "the client wrote its JSON summary")
    with open(summary_path) as f:
        r = json.load(f)
    g, vs, tc, m = r["goal"], r["vehicle_state"], r["thrust_command"], r["matched"]
    check(m["depth_goal_readers"] >= 1 and m["goal_status_writers"] >= 1,
          f"Cyclone matched the generator's endpoints ({m})")
    check(not rejected, "Cyclone rejected none of the stack's discovery data"
          + ("" if args.trace != "none" else " (trace off: not checked)"))
    check(g["final_state"] == "REACHED",
          f"goal {g['goal_id']} REACHED (statuses {g['states_seen']}, error '{r['error']}')")
    check(g.get("target_depth_m") == depth, f"status echoes the target depth {depth} m")
    check(vs["samples"] >= 50 and tc["samples"] >= 50,
          f"{vs['samples']} VehicleState and {tc['samples']} ThrustCommand samples of '{vehicle}'")
    check(vs["other_vehicle"] == 0 and tc["other_vehicle"] == 0, "no sample of another vehicle")
    check(vs["non_finite"] == 0 and tc["non_finite"] == 0, "every sample finite")
    check(vs["last_seq"] > vs["first_seq"] and tc["last_seq"] > tc["first_seq"], "sequence numbers advance")
    z = vs["last_depth_m"]
    check(z is not None and math.isfinite(z) and abs(z - depth) <= 0.05,
          f"last VehicleState depth {z} m is within 5 cm of the target {depth} m")
    check("TRACKING" in tc["modes_seen"], f"the controller tracked the plan (modes {tc['modes_seen']})")
    check(r["ok"] and p.returncode == 0, f"client exit {p.returncode}, ok={r['ok']}")


if __name__ == "__main__":
    sys.exit(run_cases(CASES, "uuv-interop", extra_args=(
        ("--client", "uuv_cyclone_client binary (default: BIN/uuv_cyclone_client)"),
        ("--trace", "Cyclone trace verbosity: finest (default), config, none"),
        ("--cyclone-uri", "CYCLONEDDS_URI for the client instead of the generated one"))))
