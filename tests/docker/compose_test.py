#!/usr/bin/env python3
"""The containers under test (`make compose-test`, ctest label `docker`): builds the image from
a clean copy of the source tree, runs the compose profiles `sim` and `hil` to mission
completion, and checks what a user's first commands would show.

  python3 tests/docker/compose_test.py --repo REPO [--profiles sim,hil] [--domain 212]
                                       [--mission demo.yaml] [--keep DIR] [--json FILE]

Per profile, secured as compose.yaml runs by default (a keystore made on the host with the
clean copy's uuv_keys, tests/security/stack_keystore.py, owned by the containers' uid 10001,
mounted through UUV_KEYSTORE): `docker-compose up --abort-on-container-exit --exit-code-from
mission_planner` exit 0; every service of the profile healthy at least once (polled from `docker ps`); the
recording copied out of the `recordings` volume and validated (`uuv_bag info` in the image:
indexed, vehicle_state and thrust_command recorded; and @mcap/core's verify.cjs when node and
tests/mcap/verify/node_modules exist); the planner's report: every leg done; hil, while real
time was kept: every leg's true tracking error (the emulator's hil_trace.csv against the
recorded setpoints, tests/e2e/hil_truth.py) within 5 mm and the planner's figure within 8 mm;
hil: the ESC line (hil_pwm.csv) neutral until the driver armed, thrust after. Then `down
--volumes` and a check that no container or volume of the run is left.

The clean copy: the files git knows (tracked + untracked, not ignored) of REPO, i.e. never the
worktree's build directories. Engine: DOCKER_HOST, else /run/uuv-docker/docker.sock (started
by ../shared/tools/docker-engine start); exit 77 (skipped) when no engine is reachable or
docker / docker-compose are missing. Exit 1 when the image does not build or a check fails.
The classic builder is used (DOCKER_BUILDKIT=0, --force-rm: a failed build leaves no container): BuildKit would fetch its frontend image from a
registry, and none may be reachable.
"""
import argparse
import csv
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "e2e"))
from hil_truth import truth  # noqa: E402
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "security"))
import stack_keystore  # noqa: E402

SKIP = 77
# hil legs, as tests/e2e/e2e_hil.py: the TRUE tracking error (the emulator's plant trace
# against the plan) within LEG_BOUND_HIL_M (the 5 mm) and the planner's figure (on the
# estimate, with the filter's noise) within EST_LEG_BOUND_HIL_M, judged only while the loop
# kept real time (the summaries of the emulator and the depth sensor: no plant step / tick
# more than 10 ms late); when it did not, the late steps are reported, every other check is
# made, and the test exits 77 (skipped) with that reason: never a looser bound in their place.
LEG_BOUND_HIL_M = float(os.environ.get("UUV_HIL_LEG_BOUND_M", "0.005"))
EST_LEG_BOUND_HIL_M = float(os.environ.get("UUV_HIL_EST_LEG_BOUND_M", "0.008"))
REALTIME_OVERRUNS = 0
ENGINE_SOCK = "/run/uuv-docker/docker.sock"


class Failure(Exception):
    pass


def log(msg):
    print(msg, flush=True)


def check(cond, msg):
    if not cond:
        raise Failure(msg)
    log(f"  ok: {msg}")


def run(cmd, timeout=600, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, **kw)


def engine_env():
    env = dict(os.environ)
    if not env.get("DOCKER_HOST") and os.path.exists(ENGINE_SOCK):
        env["DOCKER_HOST"] = "unix://" + ENGINE_SOCK
    env["DOCKER_BUILDKIT"] = "0"
    return env


def compose_cmd(env):
    if shutil.which("docker-compose"):
        return ["docker-compose"]
    r = run(["docker", "compose", "version"], env=env)
    return ["docker", "compose"] if r.returncode == 0 else None


def clean_copy(repo, dest):
    """The files git knows (tracked + untracked, not ignored) copied to dest."""
    r = run(["git", "-C", repo, "ls-files", "-z", "--cached", "--others", "--exclude-standard"])
    if r.returncode != 0:
        raise Failure(f"{repo} is not a git work tree (git ls-files: {r.stderr.strip()})")
    files = [f for f in r.stdout.split("\0") if f and os.path.lexists(os.path.join(repo, f))]
    for f in files:
        src, dst = os.path.join(repo, f), os.path.join(dest, f)
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        if os.path.islink(src):
            os.symlink(os.readlink(src), dst)
        else:
            shutil.copy2(src, dst)
    return len(files)


class HealthWatch:
    """Polls `docker ps` for the project's containers; remembers who was healthy once."""

    def __init__(self, env, project):
        self.env, self.project = env, project
        self.healthy, self.seen, self.stop = set(), set(), False
        self.t = threading.Thread(target=self.loop, daemon=True)
        self.t.start()

    def loop(self):
        while not self.stop:
            r = run(["docker", "ps", "-a", "--filter", f"label=com.docker.compose.project={self.project}",
                     "--format", '{{.Label "com.docker.compose.service"}}\t{{.Status}}'], env=self.env, timeout=60)
            for line in r.stdout.splitlines():
                svc, _, status = line.partition("\t")
                self.seen.add(svc)
                if "(healthy)" in status:
                    self.healthy.add(svc)
            time.sleep(1.0)

    def close(self):
        self.stop = True
        self.t.join(timeout=10)


def leftovers(env, project):
    c = run(["docker", "ps", "-aq", "--filter", f"label=com.docker.compose.project={project}"], env=env).stdout.split()
    v = run(["docker", "volume", "ls", "-q", "--filter", f"label=com.docker.compose.project={project}"],
            env=env).stdout.split()
    return c, v


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def validate_recording(env, image, rec_dir, repo):
    mcaps = sorted(f for f in os.listdir(rec_dir) if f.endswith(".mcap") and not os.path.islink(os.path.join(rec_dir, f)))
    check(mcaps, f"a recording in the volume: {mcaps}")
    name = mcaps[-1]
    r = run(["docker", "run", "--rm", "--network", "none", "-v", f"{rec_dir}:/r:ro", image, "uuv_bag", "info",
             f"/r/{name}"], env=env, timeout=300)
    check(r.returncode == 0, f"uuv_bag info {name} (in the image): exit {r.returncode} {r.stderr.strip()[-300:]}")
    text = r.stdout
    check("index:       indexed" in text, "the recording is closed and indexed")
    for topic in ("uuv/vehicle_state", "uuv/thrust_command", "uuv/thruster_status"):
        line = next((l for l in text.splitlines() if topic in l), "")
        nums = [int(w) for w in line.replace(",", " ").split() if w.isdigit()]
        check(line and nums and max(nums) > 0, f"{topic} recorded: '{line.strip()[:100]}'")
    verify = os.path.join(repo, "tests/mcap/verify")
    modules = os.environ.get("UUV_MCAP_NODE_MODULES") or os.path.join(verify, "node_modules")
    if shutil.which("node") and os.path.isfile(os.path.join(modules, "@mcap/core/package.json")):
        r = run(["node", os.path.join(verify, "verify.cjs"), os.path.join(rec_dir, name)],
                env=dict(os.environ, NODE_PATH=modules), timeout=300)
        check(r.returncode == 0, f"@mcap/core verify.cjs: {r.stdout.strip().splitlines()[-1:] or r.stderr.strip()[-300:]}")
    else:
        log("  (node or tests/mcap/verify/node_modules missing: the @mcap/core check is skipped)")
    return name


def late_steps(up_log):
    """Emulator plant steps + depth-sensor ticks more than 10 ms late (their summary lines)."""
    text = open(up_log, errors="replace").read()
    n = 0
    for name in ("vehicle_emulator", "depth_sensor"):
        m = re.search(name + r".*summary:.*overruns (\d+)", text)
        check(m is not None, f"hil: the {name}'s summary (overruns) is in the log")
        n += int(m.group(1))
    return n


def check_report(rec_dir, profile, hil_bound=EST_LEG_BOUND_HIL_M):
    """Every leg done; hil: the planner's figure (on the estimate) within hil_bound (None: not
    judged). Returns the worst leg's figure and the legs."""
    with open(os.path.join(rec_dir, "mission_report.json")) as f:
        rep = json.load(f)
    worst = 0.0
    for i, leg in enumerate(rep["legs"]):
        worst = max(worst, leg["max_depth_err_m"])
        log(f"    leg {i + 1}: max |z - setpoint| {leg['max_depth_err_m'] * 1e3:.2f} mm (planner, on the estimate), "
            f"done {leg['done']}")
        check(leg["done"], f"{profile}: leg {i + 1} done")
        if profile == "hil" and hil_bound is not None:
            check(leg["max_depth_err_m"] <= hil_bound, f"hil: leg {i + 1}, planner's figure within {hil_bound * 1e3:.0f} mm")
    return worst, rep["legs"]


def check_truth(env, image, rec_dir, mcap, legs, bound):
    """hil: each leg's TRUE tracking error (hil_trace.csv, the water, against the recorded
    setpoints; uuv_bag export in the image) within bound (None: not judged, only matched).
    Returns the worst."""
    out = os.path.join(rec_dir, "export")
    os.makedirs(out, exist_ok=True)
    os.chmod(out, 0o777)  # the image's user writes here
    rows = {}
    for topic in ("uuv/depth_setpoint", "uuv/vehicle_state"):
        name = topic.replace("/", "_") + ".csv"
        r = run(["docker", "run", "--rm", "--network", "none", "-v", f"{rec_dir}:/r:ro", "-v", f"{out}:/o", image,
                 "uuv_bag", "export", f"/r/{mcap}", "--topic", topic, "--csv", f"/o/{name}"], env=env, timeout=300)
        check(r.returncode == 0, f"uuv_bag export {topic} (in the image): exit {r.returncode} {r.stderr.strip()[-300:]}")
        rows[topic] = read_csv(os.path.join(out, name))
    est = truth(read_csv(os.path.join(rec_dir, "hil_trace.csv")), read_csv(os.path.join(rec_dir, "hil_pwm.csv")),
                rows["uuv/depth_setpoint"], rows["uuv/vehicle_state"])
    errs = [est["true_err"].get(int(leg["goal_id"])) for leg in legs]
    log("    true tracking error per leg (the emulator's depth against the plan): " +
        " / ".join("-" if e is None else f"{e * 1e3:.2f}" for e in errs) + " mm")
    for i, e in enumerate(errs):
        check(e is not None, f"hil: leg {i + 1}: states matched to the plant trace")
        if bound is not None:
            check(e <= bound, f"hil: leg {i + 1} true tracking error {e * 1e3:.2f} mm within {bound * 1e3:.0f} mm")
    return max(errs)


def check_arming(rec_dir):
    pwm = read_csv(os.path.join(rec_dir, "hil_pwm.csv"))
    us = [[int(v) for k, v in r.items() if k.startswith("us_")] for r in pwm]
    first = next((i for i, u in enumerate(us) if any(x != 1500 for x in u)), None)
    check(first is not None, f"thrust on the ESC line ({len(pwm)} $PWM sentences)")
    lead = float(pwm[first]["t_s"]) - float(pwm[0]["t_s"])
    check(first >= 150 and lead >= 1.5,
          f"arming before thrust: the first {first} sentences ({lead:.2f} s; --arm-delay 2.0) are neutral")


CONTAINER_UID = 10001  # the image's user (docker/Dockerfile): it must read the key files


def make_keystore(src, tmp):
    """The host keystore compose.yaml mounts at /keystore (UUV_KEYSTORE): made with the clean
    copy's uuv_keys (the image has none), readable by the containers' user only."""
    ks = os.path.join(tmp, "keystore")
    shutil.rmtree(ks, ignore_errors=True)
    try:
        stack_keystore.make(["python3", os.path.join(src, "services", "keys", "uuv_keys.py")], src, ks, tmp)
    except stack_keystore.KeystoreError as e:
        raise Failure(str(e))
    for root, dirs, files in os.walk(ks):
        for n in [root] + [os.path.join(root, f) for f in files]:
            os.chown(n, CONTAINER_UID, CONTAINER_UID)
    return ks


def run_profile(args, env, dc, src, image, profile, domain, tmp, keystore):
    project = f"uuvct{os.getpid()}{profile}"
    compose = dc + ["-p", project, "-f", os.path.join(src, "docker/compose.yaml"), "--profile", profile]
    # secured, as compose.yaml runs by default: the test's keystore in place of ../keystore
    penv = dict(env, UUV_IMAGE=image, UUV_DOMAIN=str(domain), UUV_MISSION=args.mission,
                UUV_VEHICLE_ID=f"ct-{profile}", UUV_KEYSTORE=keystore)
    penv.pop("UUV_SECURITY", None)
    log(f"[{profile}] {' '.join(compose)} up (domain {domain})")
    watch = HealthWatch(env, project)
    t0 = time.time()
    figures = {"profile": profile}
    try:
        logf = os.path.join(tmp, f"{profile}_up.log")
        with open(logf, "w") as out:
            p = subprocess.Popen(compose + ["up", "--no-build", "--abort-on-container-exit",
                                            "--exit-code-from", "mission_planner"],
                                 stdout=out, stderr=subprocess.STDOUT, env=penv, start_new_session=True)
            try:
                rc = p.wait(timeout=args.timeout)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, 15)
                p.wait(timeout=60)
                rc = None
        figures["run_s"] = round(time.time() - t0, 1)
        watch.close()
        tail = "\n".join("    " + l for l in open(logf, errors="replace").read().splitlines()[-30:])
        check(rc == 0, f"[{profile}] mission_planner exit {rc} ({figures['run_s']} s)" + ("" if rc == 0 else "\n" + tail))
        # Every container the profile started (docker-compose 1.29's `config --services` lists
        # the services of every profile).
        expected = set(watch.seen)
        check("mission_planner" in expected and len(expected) >= 5, f"[{profile}] containers: {sorted(expected)}")
        missing = expected - watch.healthy
        check(not missing, f"[{profile}] every service became healthy: {sorted(watch.healthy)}"
              + (f" (never healthy: {sorted(missing)})" if missing else ""))
        cid = run(compose + ["ps", "-q", "recorder"], env=penv).stdout.strip()
        check(cid, f"[{profile}] the recorder's container exists")
        rec_dir = os.path.join(tmp, f"recordings_{profile}")
        r = run(["docker", "cp", f"{cid}:/recordings", rec_dir], env=env)
        check(r.returncode == 0, f"[{profile}] recordings copied out of the volume: {r.stderr.strip()}")
        figures["recording"] = validate_recording(env, image, rec_dir, args.repo)
        bound, est_bound = LEG_BOUND_HIL_M, EST_LEG_BOUND_HIL_M
        if profile == "hil":
            # The summaries are written at the stop, after `up` stopped following the logs.
            svc_log = os.path.join(tmp, "hil_services.log")
            with open(svc_log, "w") as out:
                subprocess.run(compose + ["logs", "--no-color", "vehicle_emulator", "depth_sensor_hil"],
                               stdout=out, stderr=subprocess.STDOUT, env=penv, timeout=120)
            figures["late_steps"] = late_steps(svc_log)
            if figures["late_steps"] > REALTIME_OVERRUNS:
                bound = est_bound = None
                figures["not_judged"] = (
                    f"hil: {figures['late_steps']} emulator plant steps / depth-sensor ticks more than 10 ms late: "
                    f"real time was not kept, the {LEG_BOUND_HIL_M * 1e3:.0f} mm true and "
                    f"{EST_LEG_BOUND_HIL_M * 1e3:.0f} mm planner's per-leg bounds were not judged")
                log("  " + figures["not_judged"])
            else:
                log("  hil: real time kept (no emulator step, no depth-sensor tick > 10 ms late)")
        worst, legs = check_report(rec_dir, profile, est_bound)
        figures["worst_leg_error_mm"] = round(1e3 * worst, 2)
        if profile == "hil":
            figures["worst_leg_true_error_mm"] = round(1e3 * check_truth(env, image, rec_dir, figures["recording"],
                                                                          legs, bound), 2)
            check_arming(rec_dir)
    finally:
        watch.close()
        r = run(compose + ["down", "--volumes", "--remove-orphans", "-t", "10"], env=penv)
        c, v = leftovers(env, project)
        if r.returncode != 0 or c or v:
            raise Failure(f"[{profile}] teardown: down exit {r.returncode}, containers left {c}, volumes left {v}")
        log(f"  ok: [{profile}] torn down: no container, no volume of {project} left")
    return figures


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repo", required=True)
    ap.add_argument("--profiles", default="sim,hil")
    ap.add_argument("--domain", type=int, default=212, help="first DDS domain (one per profile)")
    ap.add_argument("--mission", default="demo.yaml", help="a file in configs/missions")
    ap.add_argument("--image", default="uuv-stack:compose-test")
    ap.add_argument("--timeout", type=float, default=400, help="per profile run [s]")
    ap.add_argument("--reuse-image", action="store_true",
                    help="skip the build and run the profiles on --image as it is (a quick rerun; "
                         "configs/ of the clean copy are mounted over the image's)")
    ap.add_argument("--keep", help="work directory (kept)")
    ap.add_argument("--json", help="write the figures here")
    args = ap.parse_args()
    env = engine_env()
    if not shutil.which("docker"):
        log("SKIPPED: no docker CLI (apt-get install docker.io; start an engine: ../shared/tools/docker-engine start)")
        return SKIP
    r = run(["docker", "info", "--format", "{{.ServerVersion}}"], env=env, timeout=60)
    if r.returncode != 0:
        log(f"SKIPPED: no Docker engine reachable at {env.get('DOCKER_HOST', 'the default socket')} "
            f"({r.stderr.strip()[-200:]}); start one: ../shared/tools/docker-engine start")
        return SKIP
    dc = compose_cmd(env)
    if not dc:
        log("SKIPPED: neither docker-compose nor `docker compose` is installed")
        return SKIP
    log(f"engine {r.stdout.strip()} at {env.get('DOCKER_HOST', 'default')}, {' '.join(dc)}")
    tmp = args.keep or tempfile.mkdtemp(prefix="uuv-compose-test-")
    os.makedirs(tmp, exist_ok=True)
    src = os.path.join(tmp, "src")
    shutil.rmtree(src, ignore_errors=True)
    figures = {"profiles": []}
    try:
        n = clean_copy(args.repo, src)
        log(f"clean copy: {n} files of {args.repo} -> {src}")
        if args.reuse_image:
            log(f"  (--reuse-image: {args.image} as it is, not rebuilt)")
        else:
            t0 = time.time()
            blog = os.path.join(tmp, "build.log")
            with open(blog, "w") as out:
                rb = subprocess.run(["docker", "build", "--force-rm", "--network", "host", "-f", "docker/Dockerfile", "-t", args.image,
                                     "."], cwd=src, stdout=out, stderr=subprocess.STDOUT, env=env, timeout=5400)
            figures["build_s"] = round(time.time() - t0, 1)
            tail = "\n".join("    " + l for l in open(blog, errors="replace").read().splitlines()[-25:])
            check(rb.returncode == 0, f"image {args.image} built from the clean copy ({figures['build_s']} s)"
                  + ("" if rb.returncode == 0 else f": exit {rb.returncode}\n{tail}"))
        size = run(["docker", "image", "inspect", args.image, "--format", "{{.Size}}"], env=env).stdout.strip()
        figures["image_mb"] = round(int(size) / 1e6, 1) if size.isdigit() else None
        log(f"  image size: {figures['image_mb']} MB")
        keystore = make_keystore(src, tmp)
        log(f"keystore: {keystore} (owner uid {CONTAINER_UID})")
        for i, prof in enumerate(p for p in args.profiles.split(",") if p):
            figures["profiles"].append(run_profile(args, env, dc, src, args.image, prof, args.domain + i, tmp,
                                                   keystore))
    except Failure as e:
        log(f"FAILED: {e}\n(files kept in {tmp})")
        return 1
    finally:
        if args.json:
            with open(args.json, "w") as f:
                json.dump(figures, f, indent=1)
    log("figures: " + json.dumps(figures))
    if not args.keep:
        shutil.rmtree(tmp, ignore_errors=True)
    not_judged = [p["not_judged"] for p in figures["profiles"] if p.get("not_judged")]
    if not_judged:
        log("SKIPPED: every other check passed, but " + "; ".join(not_judged))
        return SKIP
    log("PASSED compose-test")
    return 0


if __name__ == "__main__":
    sys.exit(main())
