#!/usr/bin/env python3
"""`cmake --install` to a temporary prefix, then the installed programs run from it, with the
working directory outside the source tree, and find their default data files there (ctest
deploy_install, label `deploy`).

  python3 tests/deploy/install_test.py --build BUILD --repo REPO --domain N [--keep DIR]

Checks: the install exits 0 and puts the programs in P/bin and the data files in
P/share/uuv (vehicles, launch files, DDS profiles, missions, security policy, IDL); every
installed program answers --help with exit 0; uuv_design's --help names its default vehicle
inside P/share/uuv and uuv_goal without --vehicle / --profiles loads them; `uuv_design paper` (the vehicle from its default) prints the paper's table;
`uuv_launch` refuses a bad copy of an installed launch file naming file:line, and runs the
installed share/uuv/launch/sim_lockstep.yaml (lockstep, the demo mission, on domain N) to
the mission's end, the recording written under the prefix; `uuv_bag info` reads it (the
recorder's IDL schemas came from P/share/uuv/idl).

No read from the source or the build tree: as root, everything runs in a private mount
namespace (unshare -m) where REPO and BUILD are hidden under empty tmpfs mounts, so a
program that still looked there finds nothing and fails. Without root / unshare, exit 77
(skipped) with that reason.
"""
import argparse
import glob
import os
import shutil
import subprocess
import sys
import tempfile

SKIP = 77
PROGRAMS = ["uuv_design", "uuv_launch", "uuv_goal", "uuv_mission_planner", "uuv_trajectory_generator",
            "uuv_controller", "uuv_thruster_driver", "uuv_plant_simulator", "uuv_depth_sensor", "uuv_bag",
            "uuv_vehicle_emulator", "uuv_ident", "uuv_keys"]
DATA = ["vehicles/seamor.yaml", "launch/sim.yaml", "launch/sim_lockstep.yaml", "dds/profiles.xml",
        "missions/demo.yaml", "security/policy.yaml", "idl/VehicleState.idl"]


class Failure(Exception):
    pass


def check(cond, msg):
    if not cond:
        raise Failure(msg)
    print("  ok:", msg, flush=True)


def hidden_runner(hide):
    """A command prefix that runs its command with the directories `hide` covered by empty
    tmpfs mounts (a private mount namespace: nothing leaks to the host), or None."""
    if os.geteuid() != 0 or not shutil.which("unshare"):
        return None
    mounts = " && ".join(f"mount -t tmpfs -o size=1m,mode=0755 uuv-hidden '{d}'" for d in hide)
    probe = subprocess.run(["unshare", "-m", "--propagation", "private", "sh", "-c", mounts + " && true"],
                           capture_output=True, text=True)
    if probe.returncode != 0:
        return None
    return lambda cmd: ["unshare", "-m", "--propagation", "private", "sh", "-c",
                        mounts + ' && exec "$@"', "hidden"] + cmd


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--keep")
    a = ap.parse_args()
    repo = os.path.realpath(a.repo)
    build = os.path.realpath(a.build)
    tmp = a.keep or tempfile.mkdtemp(prefix="uuv-install-")
    os.makedirs(tmp, exist_ok=True)
    if os.path.realpath(tmp).startswith(repo + os.sep) or os.path.realpath(tmp).startswith(build + os.sep):
        print(f"FAILED: the work directory {tmp} must be outside the source and build trees")
        return 1
    hide = [repo] if build.startswith(repo + os.sep) else [repo, build]
    hidden = hidden_runner(hide)
    if hidden is None:
        print("SKIPPED: hiding the source tree needs root and unshare (util-linux): without it a "
              "read from the source tree could not be told from one from the prefix")
        return SKIP
    prefix = os.path.join(tmp, "prefix")
    work = os.path.join(tmp, "cwd")
    os.makedirs(work, exist_ok=True)
    try:
        r = subprocess.run(["cmake", "--install", build, "--prefix", prefix], capture_output=True, text=True)
        check(r.returncode == 0, f"cmake --install {build} --prefix {prefix}: exit {r.returncode} "
              f"{r.stderr.strip()[-400:]}")
        for p in PROGRAMS:
            check(os.access(os.path.join(prefix, "bin", p), os.X_OK), f"installed: bin/{p}")
        for d in DATA:
            check(os.path.isfile(os.path.join(prefix, "share/uuv", d)), f"installed: share/uuv/{d}")

        def run(cmd, timeout=60):
            return subprocess.run(hidden(cmd), capture_output=True, text=True, cwd=work, timeout=timeout)

        r = run(["sh", "-c", f"ls '{repo}' | wc -l"])
        check(r.returncode == 0 and r.stdout.strip() == "0", f"the source tree {repo} is hidden (empty) for the checks")
        share = os.path.join(prefix, "share/uuv")
        for p in PROGRAMS:
            r = run([os.path.join(prefix, "bin", p), "--help"])
            check(r.returncode == 0, f"{p} --help from the prefix: exit {r.returncode} {r.stderr.strip()[-300:]}")
        r = run([os.path.join(prefix, "bin", "uuv_design"), "plan", "--help"])
        check(os.path.join(share, "vehicles/seamor.yaml") in r.stdout,
              f"uuv_design plan --help names its default vehicle file inside {share}")
        # No --vehicle / --profiles: the defaults come from the prefix (a missing default is
        # exit 2 naming the option); nobody answers on this domain: the goal times out.
        r = run([os.path.join(prefix, "bin", "uuv_goal"), "--domain", str(a.domain), "--depth", "3",
                 "--timeout", "1"])
        check(r.returncode != 2 and "does not exist" not in r.stderr,
              f"uuv_goal without --vehicle / --profiles loads its defaults from the prefix (exit "
              f"{r.returncode}, no goal status on an empty domain): {r.stderr.strip()[-300:]}")
        r = run([os.path.join(prefix, "bin", "uuv_design"), "paper"], timeout=300)
        check(r.returncode == 0 and len(r.stdout.splitlines()) > 5,
              f"uuv_design paper from the prefix (default vehicle): exit {r.returncode}, "
              f"{len(r.stdout.splitlines())} lines {r.stderr.strip()[-300:]}")
        # next to the installed one: its relative paths (../vehicles/...) resolve in the prefix
        bad = os.path.join(share, "launch/bad_launch.yaml")
        with open(os.path.join(share, "launch/sim_lockstep.yaml")) as f:
            text = f.read()
        check("control_rate_hz: 100" in text, "the installed sim_lockstep.yaml sets control_rate_hz: 100")
        with open(bad, "w") as f:
            f.write(text.replace("control_rate_hz: 100", "control_rate_hz: -5"))
        r = run([os.path.join(prefix, "bin", "uuv_launch"), bad])
        check(r.returncode == 2 and "bad_launch.yaml:" in r.stderr and "control_rate_hz" in r.stderr,
              f"uuv_launch refuses the bad copy naming file:line and the key: exit {r.returncode}: "
              f"{r.stderr.strip()[-300:]}")
        launch = os.path.join(share, "launch/sim_lockstep.yaml")
        r = run([os.path.join(prefix, "bin", "uuv_launch"), launch, "--domain", str(a.domain)], timeout=300)
        tail = "\n".join("    " + line for line in (r.stdout + r.stderr).splitlines()[-25:])
        check(r.returncode == 0, f"uuv_launch {launch} (lockstep demo mission) from the prefix: exit "
              f"{r.returncode}\n{tail}")
        recs = sorted(glob.glob(os.path.join(prefix, "share/recordings/*.mcap")))
        check(recs, f"the launch's recording under the prefix ({os.path.join(prefix, 'share/recordings')})")
        r = run([os.path.join(prefix, "bin", "uuv_bag"), "info", recs[-1]])
        check(r.returncode == 0 and "uuv/vehicle_state" in r.stdout,
              f"uuv_bag info of it: exit {r.returncode}, vehicle_state recorded")
    except Failure as e:
        print(f"FAILED: {e}\n(files kept in {tmp})")
        return 1
    print("PASSED install")
    if not a.keep:
        shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
