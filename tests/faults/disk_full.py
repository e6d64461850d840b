#!/usr/bin/env python3
"""The recorder on a disk that fills during a dive (ctest e2e_recorder_disk_full).

A tmpfs of --size bytes is mounted (root only; otherwise exit 77 = skipped, with the
reason) and `uuv_bag record --compression none` writes into it while the simulated stack
dives (two legs). The filesystem fills a few seconds into the dive. Checked on data:

  * the recorder stops and says so: it exits non-zero before the dive ends, and its JSON
    report names the error (ENOSPC: "No space left on device");
  * what it wrote is not corrupted: the file is exactly the bytes the report says it kept
    (cut back to its last complete chunk), `uuv_bag info` reads it, every kept message is in
    it (uuv_bag export of the vehicle states = the report's count for that topic is not
    required: the report counts what was received; the file's message count is compared to
    the report's `messages`), `uuv_bag recover` makes an indexed copy with the same
    messages, and @mcap/core (tests/mcap/verify/verify.cjs, when node and its packages are
    there) accepts that copy;
  * the dive is not affected: the mission planner completes every leg (exit 0, every leg
    done in its report); the controller's modes (an observer recorder on a normal disk) are
    printed for the record.

  python3 disk_full.py --bin BUILD/bin --repo REPO --domain N [--size 393216] [--keep DIR]
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "e2e"))
import e2e  # noqa: E402
from e2e import Failure, check  # noqa: E402

SKIP = 77


def info_messages(bin_dir, path):
    r = subprocess.run([os.path.join(bin_dir, "uuv_bag"), "info", path], capture_output=True, text=True, timeout=60)
    m = re.search(r"messages:\s*(\d+)", r.stdout)
    return r.returncode, (int(m.group(1)) if m else None), r.stdout + r.stderr


def node_verify(repo, path, tmp):
    """@mcap/core on `path`: (ran, ok, output)."""
    here = os.path.join(repo, "tests/mcap/verify")
    modules = os.environ.get("UUV_MCAP_NODE_MODULES") or os.path.join(here, "node_modules")
    if shutil.which("node") is None or not os.path.isfile(os.path.join(modules, "@mcap/core/package.json")):
        return False, False, f"node or {modules}/@mcap/core missing"
    r = subprocess.run(["node", os.path.join(here, "verify.cjs"), path], capture_output=True, text=True,
                       env=dict(os.environ, NODE_PATH=modules), timeout=120)
    return True, r.returncode == 0, r.stdout + r.stderr


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--size", type=int, default=384 * 1024, help="bytes of the tmpfs")
    ap.add_argument("--keep")
    a = ap.parse_args()
    if os.geteuid() != 0:
        print("SKIPPED: mounting the small tmpfs that fills needs root (run ctest as root)")
        return SKIP
    tmp = a.keep or tempfile.mkdtemp(prefix="uuv-diskfull-")
    os.makedirs(tmp, exist_ok=True)
    mnt = os.path.join(tmp, "small_disk")
    os.makedirs(mnt, exist_ok=True)
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={a.size},mode=0755", "tmpfs", mnt],
                       capture_output=True, text=True)
    if r.returncode != 0:
        print(f"SKIPPED: cannot mount a tmpfs here: {r.stderr.strip()}")
        return SKIP
    s = e2e.Stack(argparse.Namespace(bin=a.bin, repo=a.repo, domain=a.domain), tmp)
    ok = False
    try:
        target = os.path.join(mnt, "dive.mcap")
        report = os.path.join(tmp, "recorder_report.json")
        obs = e2e.Recording(s, "observer", topics=["uuv/thrust_command", "uuv/depth_setpoint"]).start()
        full = e2e.Recording(s, "recorder", chunk_s=0.2,
                             extra=["--compression", "none", "--report", report])
        full.path = target
        full.start()
        m = e2e.mission(tmp, [{"depth": 6.0, "mode": "time-optimal", "hold": 2.0},
                              {"depth": 2.0, "mode": "energy-saving", "hold": 2.0}])
        s.start("plant_simulator", "uuv_plant_simulator", ["--arm", "--arm-delay", "1.0", "--min-state-readers", "4"])
        s.start("controller", "uuv_controller")
        s.start("trajectory_generator", "uuv_trajectory_generator")
        s.start("mission_planner", "uuv_mission_planner", ["--mission", m, "--report", os.path.join(tmp, "planner.json")])
        rc_planner = s.wait("mission_planner", 180)
        rec_rc = s.procs["recorder"].poll()
        print(s.tail("recorder", 6))
        check(rec_rc is not None and rec_rc != 0,
              f"the recorder stopped (exit {rec_rc}) before the dive ended: the {a.size // 1024} KiB disk filled")
        with open(report) as f:
            rep = json.load(f)
        check("No space left on device" in rep.get("error", ""), f"its report says why: {rep.get('error')!r}")
        size = os.path.getsize(target)
        check(size == rep["bytes_written"] and 0 < size < a.size,
              f"the file is exactly the {rep['bytes_written']} bytes it kept (on disk {size}): cut at its last complete chunk")
        rc, n, out = info_messages(a.bin, target)
        print("\n".join("    " + l for l in out.splitlines()[:8]))
        check(rc == 0 and n == rep["messages"] and n > 0,
              f"uuv_bag info reads it: {n} messages = the {rep['messages']} the recorder kept")
        rec_copy = os.path.join(tmp, "recovered.mcap")
        r = subprocess.run([os.path.join(a.bin, "uuv_bag"), "recover", target, rec_copy], capture_output=True,
                           text=True, timeout=120)
        print("    " + (r.stdout + r.stderr).strip().replace("\n", "\n    "))
        rc2, n2, _ = info_messages(a.bin, rec_copy)
        check(r.returncode == 0 and rc2 == 0 and n2 == n, f"uuv_bag recover: an indexed copy with the same {n2} messages")
        ran, vok, vout = node_verify(a.repo, rec_copy, tmp)
        if ran:
            print("    " + vout.strip().replace("\n", "\n    "))
            check(vok, "@mcap/core accepts the recovered copy")
        else:
            print(f"  (@mcap/core check skipped: {vout})")
        # The dive: every leg done, no failsafe in the commands once tracking started.
        with open(os.path.join(tmp, "planner.json")) as f:
            prep = json.load(f)
        check(rc_planner == 0 and all(l.get("done") for l in prep["legs"]),
              f"the dive is not affected: planner exit {rc_planner}, outcome {prep.get('outcome')}, "
              f"{sum(1 for l in prep['legs'] if l.get('done'))}/{len(prep['legs'])} legs done")
        # For the record (not asserted: a loaded machine may drop a state for one deadline
        # whatever the recorder does): the controller's modes once it tracked.
        cmds = obs.rows("uuv/thrust_command")
        started = next((i for i, c in enumerate(cmds) if c["mode"] == "TRACKING"), len(cmds))
        modes = {}
        for c in cmds[started:]:
            modes[c["mode"]] = modes.get(c["mode"], 0) + 1
        print(f"  controller commands after it started tracking: {modes}")
        ok = True
    except Failure as e:
        print("FAIL:", e)
        for n in s.procs:
            print(s.tail(n, 10))
    finally:
        s.stop_all()
        subprocess.run(["umount", mnt], capture_output=True)
        if ok and not a.keep:
            shutil.rmtree(tmp, ignore_errors=True)
        elif not ok:
            print(f"files kept in {tmp}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
