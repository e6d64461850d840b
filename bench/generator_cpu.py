#!/usr/bin/env python3
"""CPU of the trajectory generator at 100 Hz: the demo mission in real time, flown by the
simulator, controller, generator and planner of one build (--bin), and of a second build to
compare with (--bin-before, e.g. a build of an older commit), one after the other on the same
machine. Reports each service's CPU seconds per simulated second (from its --report) and the
generator's ratio after / before.

  python3 bench/generator_cpu.py --bin build/bin [--bin-before OTHER/bin] [--runs 3]
                                 [--domain 57] [--json FILE]
"""
import argparse
import json
import os
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "e2e"))
from e2e import Stack  # noqa: E402

SERVICES = ("plant_simulator", "controller", "trajectory_generator", "mission_planner")


def fly(bin_dir, repo, domain):
    """One demo mission; returns {service: cpu seconds per second of the run}."""
    args = argparse.Namespace(bin=bin_dir, repo=repo, domain=domain)
    with tempfile.TemporaryDirectory(prefix="uuv-gencpu-") as tmp:
        s = Stack(args, tmp)
        reports = {n: os.path.join(tmp, n + ".json") for n in SERVICES}
        mission = os.path.join(repo, "configs/missions/demo.yaml")
        try:
            s.start("plant_simulator", "uuv_plant_simulator", ["--arm", "--report", reports["plant_simulator"]])
            s.start("controller", "uuv_controller", ["--report", reports["controller"]])
            s.start("trajectory_generator", "uuv_trajectory_generator", ["--report", reports["trajectory_generator"]])
            s.start("mission_planner", "uuv_mission_planner",
                    ["--mission", mission, "--report", reports["mission_planner"]])
            rc = s.wait("mission_planner", 240)
            if rc != 0:
                raise RuntimeError(f"{bin_dir}: the demo mission failed (exit {rc})\n{s.tail('mission_planner')}")
        finally:
            s.stop_all()
        out = {}
        for n, path in reports.items():
            with open(path) as f:
                r = json.load(f)
            out[n] = r["cpu_s"] / r["duration_s"]
        return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--bin-before")
    ap.add_argument("--repo", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--domain", type=int, default=57)
    ap.add_argument("--json")
    a = ap.parse_args()
    builds = {"after": a.bin}
    if a.bin_before:
        builds["before"] = a.bin_before
    result = {}
    for label, bin_dir in builds.items():
        runs = [fly(os.path.abspath(bin_dir), os.path.abspath(a.repo), a.domain) for _ in range(a.runs)]
        result[label] = {n: statistics.median(r[n] for r in runs) for n in SERVICES}
        shares = ", ".join(f"{n} {100 * v:.2f} %" for n, v in result[label].items())
        print(f"{label} ({bin_dir}): CPU per wall second, median of {a.runs}: {shares}")
    if "before" in result:
        ratio = result["after"]["trajectory_generator"] / result["before"]["trajectory_generator"]
        result["generator_ratio_after_before"] = ratio
        print(f"trajectory_generator CPU after / before: {ratio:.2f}")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(result, f, indent=2)


if __name__ == "__main__":
    main()
