#!/usr/bin/env python3
"""uuv_launch and the `security:` key of a launch file: the vehicle launches are secured by
default, an open domain is an explicit, loudly logged choice, bad values are named.

  launch_security.py CASE --bin build/bin --repo . --work DIR

The services are stubs (shell scripts in WORK/bin named like the programs, next to a link to
the real uuv_keys) that print the DDS-Security environment uuv_launch gave them and then wait
for the launcher's SIGTERM: what is tested is the launcher's decision, before any DDS starts
(the secured stack itself: tests/deploy launch_vehicle, tests/security e2e_secure.py).

CASE:
  secured_default  configs/launch/vehicle.yaml as shipped (its security block unchanged; only
                   vehicle/profiles made absolute, copied into WORK/repo/configs/launch): the
                   missing keystore WORK/repo/keystore is made, every service starts with
                   UUV_SECURITY = that keystore and its name as identity, no WARNING; a second
                   start checks the existing keystore and does not make a new CA; hil.yaml,
                   vehicle_sim.yaml and topside.yaml as shipped are secured too (topside does
                   not make a keystore: create false)
  refuses          the launch starts no service and exits 1 with FILE:LINE: security.keystore
                   (or --keystore) named when the keystore cannot be made (a non-empty
                   directory that is no keystore, a file), when it fails its check (a key
                   readable by others), when it is missing and create is false
  opt_out          --insecure-open-domain and `security: {mode: open}`: a WARNING at every
                   start saying that any participant can command the thrusters, the services
                   get no UUV_SECURITY (not even the launcher's own); a launch without the key
                   (sim.yaml) gets no warning
  bad_values       bad `security:` values and a vehicle launch without the key: exit 2, the
                   message names FILE:LINE: security[.field], no service starts
  service_open     (a real DDS participant: uuv_goal) the deployments' opt-out, $UUV_SECURITY
                   set but empty (docker/compose*.yaml): the service logs the open-domain
                   WARNING; with the variable unset it does not
Exit 0 pass, 1 fail.
"""
import argparse
import os
import re
import select
import shutil
import signal
import subprocess
import sys
import time

FAILS = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        FAILS.append(what)


STUB = """#!/bin/sh
echo "STUB $(basename "$0") UUV_SECURITY=${UUV_SECURITY:-<unset>} IDENTITY=${UUV_SECURITY_IDENTITY:-<unset>}"
trap 'exit 0' TERM INT
while :; do sleep 0.1; done
"""
PROGRAMS = ("uuv_controller", "uuv_thruster_driver", "uuv_depth_sensor", "uuv_plant_simulator",
            "uuv_mission_planner", "uuv_trajectory_generator", "uuv_bag", "uuv_vehicle_emulator",
            "uuv_wait_device")


def make_bin(a):
    d = os.path.join(a.work, "bin")
    os.makedirs(d)
    for p in PROGRAMS:
        path = os.path.join(d, p)
        with open(path, "w") as f:
            f.write(STUB)
        os.chmod(path, 0o755)
    os.symlink(os.path.join(a.bin, "uuv_keys"), os.path.join(d, "uuv_keys"))
    return d


def copy_launch(a, name, replace=()):
    """configs/launch/NAME as shipped, into WORK/repo/configs/launch, with the vehicle and
    profiles paths made absolute (its security block and services untouched)."""
    src = os.path.join(a.repo, "configs", "launch", name)
    text = open(src).read()
    cfg = os.path.join(a.repo, "configs")
    for key, rel in (("vehicle", "../vehicles/seamor.yaml"), ("profiles", "../dds/profiles.xml"),
                     ("mission", "../missions/demo.yaml")):
        text = re.sub(rf"^{key}: {re.escape(rel)}", f"{key}: {os.path.normpath(os.path.join(cfg, 'launch', rel))}",
                      text, flags=re.M)
    for old, new in replace:
        check(old in text, f"{name} contains '{old.strip()}'")
        text = text.replace(old, new)
    d = os.path.join(a.work, "repo", "configs", "launch")
    os.makedirs(d, exist_ok=True)
    path = os.path.join(d, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def launch(a, bin_dir, path, *extra, env_extra=None, run_s=None, timeout=60):
    """uuv_launch PATH; with run_s, SIGINT once every stub printed its line (or after run_s).
    Returns (exit code, output, seconds)."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("UUV_")}
    env.update(env_extra or {})
    cmd = [os.path.join(a.bin, "uuv_launch"), path, "--bin-dir", bin_dir, "--domain", str(a.domain), "--grace", "2",
           *extra]
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env, start_new_session=True)
    data = b""
    deadline = t0 + (run_s if run_s is not None else timeout)
    signalled = False
    while True:
        ready, _, _ = select.select([p.stdout], [], [], 0.1)
        if ready:
            chunk = os.read(p.stdout.fileno(), 65536)
            if not chunk:
                break
            data += chunk
        text = data.decode(errors="replace")
        m = re.search(r": (\d+) services, domain", text)
        all_up = m is not None and text.count("STUB ") >= int(m.group(1))
        if run_s is not None and not signalled and (all_up or time.monotonic() > deadline):
            os.killpg(p.pid, signal.SIGINT)
            signalled = True
            deadline = time.monotonic() + timeout
        if time.monotonic() > deadline:
            os.killpg(p.pid, signal.SIGKILL)
            deadline = float("inf")
    p.wait()
    return p.returncode, data.decode(errors="replace"), time.monotonic() - t0


def stubs(out):
    """{program: (UUV_SECURITY, identity)} from the stubs' lines."""
    return {m.group(1): (m.group(2), m.group(3))
            for m in re.finditer(r"STUB (\S+) UUV_SECURITY=(\S+) IDENTITY=(\S+)", out)}


def ca_fingerprint(ks):
    r = subprocess.run(["openssl", "x509", "-in", os.path.join(ks, "identity_ca.pem"), "-noout", "-fingerprint",
                        "-sha256"], capture_output=True, text=True)
    return r.stdout.strip()


WARNING = "WARNING: OPEN DDS DOMAIN"
COMMAND = "can command the thrusters"


def case_secured_default(a):
    bin_dir = make_bin(a)
    path = copy_launch(a, "vehicle.yaml")
    ks = os.path.join(a.work, "repo", "keystore")
    rc, out, secs = launch(a, bin_dir, path, run_s=30)
    print(out[-3000:])
    print(f"first secured start (keystore made): {secs:.2f} s")
    check(rc == 130, f"vehicle.yaml: the secured launch ran until SIGINT (exit {rc})")
    check(os.path.isfile(os.path.join(ks, "governance.p7s")), f"the keystore {ks} was made")
    for s in ("controller", "thruster_driver", "depth_sensor"):
        check(os.path.isfile(os.path.join(ks, "enclaves", s, "cert.pem")), f"identity {s} issued")
    got = stubs(out)
    want = {"uuv_controller": (ks, "controller"), "uuv_thruster_driver": (ks, "thruster_driver"),
            "uuv_depth_sensor": (ks, "depth_sensor")}
    check(got == want, f"every service started with UUV_SECURITY = the keystore and its name as identity: {got}")
    check(WARNING not in out, "no open-domain WARNING")
    fp = ca_fingerprint(ks)
    rc, out, secs = launch(a, bin_dir, path, run_s=30)
    print(f"second secured start (keystore checked): {secs:.2f} s")
    check(rc == 130 and stubs(out) == want, f"a second start runs secured too (exit {rc})")
    check("uuv_keys check" in out and "uuv_keys init" not in out, "the second start checks and does not make a keystore")
    check(ca_fingerprint(ks) == fp and fp, "the identity CA is unchanged")
    # The other launches of the vehicle's domain, as shipped: every service gets the keystore
    # (hil.yaml: the driver and the sensor through uuv_wait_device).
    for name, n in (("vehicle_sim.yaml", 2), ("hil.yaml", 7)):
        rc, out, _ = launch(a, bin_dir, copy_launch(a, name), run_s=30)
        got = re.findall(r"STUB \S+ UUV_SECURITY=(\S+) ", out)
        check(rc == 130 and got == [ks] * n and WARNING not in out,
              f"{name}: its {n} services secured with the keystore (exit {rc}, {got})")
    top = copy_launch(a, "topside.yaml")
    rc, out, _ = launch(a, bin_dir, top, run_s=30)
    check(rc == 130 and set(v[0] for v in stubs(out).values()) == {ks},
          f"topside.yaml: secured with the same keystore (exit {rc})")
    shutil.rmtree(ks)
    rc, out, _ = launch(a, bin_dir, top, run_s=30)
    check(rc == 1 and "security.keystore" in out and not stubs(out) and not os.path.exists(ks),
          f"topside.yaml without the vehicle's keystore: refuses and makes none (exit {rc})")


def expect_refusal(a, bin_dir, path, what, needle, *extra):
    rc, out, _ = launch(a, bin_dir, path, *extra, run_s=30)
    print(out[-1500:])
    check(rc == 1, f"{what}: exit 1 (got {rc})")
    check("[launch] started" not in out and not stubs(out), f"{what}: no service started")
    check(needle in out, f"{what}: the message names '{needle}'")
    check("--insecure-open-domain" in out, f"{what}: the message says how to opt out")


def case_refuses(a):
    bin_dir = make_bin(a)
    path = copy_launch(a, "vehicle.yaml")
    line = next(i + 1 for i, l in enumerate(open(path)) if l.startswith("security:"))
    where = f"{path}:{line}: security.keystore"
    ks = os.path.join(a.work, "repo", "keystore")
    os.makedirs(ks)
    with open(os.path.join(ks, "notes.txt"), "w") as f:
        f.write("not a keystore\n")
    expect_refusal(a, bin_dir, path, "keystore cannot be made", where)
    check(not os.path.exists(os.path.join(ks, "governance.p7s")), "nothing was made in the foreign directory")
    shutil.rmtree(ks)
    rc, out, _ = launch(a, bin_dir, path, run_s=30)
    check(rc == 130, f"(a good keystore made for the next checks: exit {rc})")
    key = os.path.join(ks, "enclaves", "thruster_driver", "key.pem")
    os.chmod(key, 0o644)
    expect_refusal(a, bin_dir, path, "key readable by others", f"{key} is readable by others")
    check(where in launch(a, bin_dir, path, run_s=30)[1], f"the check failure names {where}")
    os.chmod(key, 0o600)
    nocreate = copy_launch(a, "vehicle.yaml", [("  create: true ", "  create: false")])
    shutil.rmtree(ks)
    expect_refusal(a, bin_dir, nocreate, "missing keystore, create: false", "security.create is false")
    check(not os.path.exists(ks), "create: false makes no keystore")
    # a file where the keystore should be
    afile = os.path.join(a.work, "a_file")
    open(afile, "w").close()
    expect_refusal(a, bin_dir, path, "--keystore that is a file", f"--keystore: {afile} is not a directory",
                   "--keystore", afile)
    # --keystore names itself as the origin
    bad = os.path.join(a.work, "not_a_keystore")
    os.makedirs(bad)
    open(os.path.join(bad, "x"), "w").close()
    expect_refusal(a, bin_dir, path, "--keystore that cannot be made", "--keystore: " + bad, "--keystore", bad)


def case_opt_out(a):
    bin_dir = make_bin(a)
    path = copy_launch(a, "vehicle.yaml")
    ks = os.path.join(a.work, "repo", "keystore")
    inherited = {"UUV_SECURITY": os.path.join(a.work, "from_the_shell")}
    for start in (1, 2):
        rc, out, secs = launch(a, bin_dir, path, "--insecure-open-domain", env_extra=inherited, run_s=30)
        print(out[-2000:])
        print(f"open start {start}: {secs:.2f} s")
        check(rc == 130, f"--insecure-open-domain start {start}: runs (exit {rc})")
        warn = [l for l in out.splitlines() if WARNING in l]
        check(len(warn) == 1 and COMMAND in warn[0] and f"DOMAIN {a.domain}" in warn[0]
              and "--insecure-open-domain" in warn[0], f"start {start}: the WARNING names the domain, the flag and "
                                                       f"that any participant can command the thrusters: {warn}")
        check(out.find(WARNING) < out.find("[launch] started"), f"start {start}: the WARNING comes before any service")
        got = stubs(out)
        check(len(got) == 3 and all(v[0] == "<unset>" for v in got.values()),
              f"start {start}: no service gets UUV_SECURITY (not even the launcher's own): {got}")
    check(not os.path.exists(ks), "the open launch made no keystore")
    opened = copy_launch(a, "vehicle.yaml", [("  mode: required ", "  mode: open    ")])
    rc, out, _ = launch(a, bin_dir, opened, run_s=30)
    warn = [l for l in out.splitlines() if WARNING in l]
    check(rc == 130 and len(warn) == 1 and COMMAND in warn[0] and "security.mode: open" in warn[0],
          f"security.mode: open: the WARNING names the file's key (exit {rc}): {warn}")
    check(all(v[0] == "<unset>" for v in stubs(out).values()) and len(stubs(out)) == 3, "mode open: no UUV_SECURITY")
    rc, out, _ = launch(a, bin_dir, path, "--insecure-open-domain", "--keystore", ks, run_s=30)
    check(rc == 2 and "excludes" in out, f"--insecure-open-domain with --keystore: a usage error (exit {rc})")
    sim = copy_launch(a, "sim.yaml")
    rc, out, _ = launch(a, bin_dir, sim, run_s=30)
    check(rc == 130 and WARNING not in out and all(v[0] == "<unset>" for v in stubs(out).values()),
          f"sim.yaml (no security key, no thruster driver): open without a warning (exit {rc})")


def case_bad_values(a):
    bin_dir = make_bin(a)
    block = "security:\n  mode: required                    # required | open\n"
    cases = [
        ("mode on", [(block, "security:\n  mode: on\n")], "security.mode", "must be one of: required, open (got 'on')"),
        ("no mode", [(block, "security:\n")], "security.mode", "missing required key"),
        ("create maybe", [("  create: true ", "  create: maybe #")], "security.create", "expected true or false"),
        ("unknown key", [("  create: true ", "  creat: true ")], "security.creat", "unknown key 'creat'"),
        ("no keystore", [("  keystore: ../../keystore ", "  #")], "security", "mode required needs keystore: DIR"),
        ("empty keystore", [("  keystore: ../../keystore ", "  keystore: '' #")], "security.keystore",
         "must name a keystore directory"),
    ]
    for what, repl, key, msg in cases:
        path = copy_launch(a, "vehicle.yaml", repl)
        rc, out, _ = launch(a, bin_dir, path, timeout=30)
        check(rc == 2, f"{what}: exit 2 (got {rc})")
        m = re.search(rf"{re.escape(path)}:(\d+): {re.escape(key)}: ", out)
        check(m is not None and msg in out, f"{what}: names {path}:LINE: {key}: ... {msg}: {out.strip()[:300]}")
        check(not stubs(out) and "[launch] started" not in out, f"{what}: no service started")
    # A vehicle launch without the key at all (the block removed).
    src = open(os.path.join(a.repo, "configs", "launch", "vehicle.yaml")).read()
    path = copy_launch(a, "vehicle.yaml", [(src[src.index("\nsecurity:"):src.index("\nservices:")], "")])
    rc, out, _ = launch(a, bin_dir, path, timeout=30)
    check(rc == 2 and re.search(rf"{re.escape(path)}:\d+: security: missing: this is a vehicle launch \(service "
                                r"'thruster_driver' at line \d+ starts uuv_thruster_driver\)", out) is not None
          and COMMAND in out and not stubs(out),
          f"vehicle launch without security: exit 2 naming the file and the key (exit {rc}): {out.strip()[:400]}")


def case_service_open(a):
    goal = os.path.join(a.bin, "uuv_goal")
    if not os.access(goal, os.X_OK):
        print("SKIPPED: uuv_goal is not built")
        sys.exit(77)
    cmd = [goal, "--domain", str(a.domain), "--vehicle-id", "open-check", "--depth", "1", "--timeout", "1",
           "--profiles", os.path.join(a.repo, "configs", "dds", "profiles.xml")]
    base = {k: v for k, v in os.environ.items() if not k.startswith("UUV_")}
    for env, want in ((dict(base, UUV_SECURITY=""), True), (base, False)):
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=60, env=env)
        out = r.stdout + r.stderr
        warn = [l for l in out.splitlines() if "OPEN DDS DOMAIN" in l]
        what = "UUV_SECURITY empty" if want else "UUV_SECURITY unset"
        print(f"{what}: exit {r.returncode}\n{out.strip()[-800:]}")
        if want:
            check(len(warn) == 1 and COMMAND in warn[0] and f"DOMAIN {a.domain}" in warn[0] and "warn" in warn[0],
                  f"{what}: the service logs the open-domain warning: {warn}")
        else:
            check(not warn, f"{what}: no open-domain warning")
        check(r.returncode in (0, 1, 3), f"{what}: uuv_goal ran (exit {r.returncode}; no answer expected)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=("secured_default", "refuses", "opt_out", "bad_values", "service_open"))
    ap.add_argument("--bin", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--domain", type=int, default=220)  # the stub cases use no DDS
    a = ap.parse_args()
    a.bin, a.repo, a.work = os.path.abspath(a.bin), os.path.abspath(a.repo), os.path.abspath(a.work)
    for p in ("uuv_launch", "uuv_keys"):
        if not os.access(os.path.join(a.bin, p), os.X_OK):
            print(f"SKIPPED: {p} is not built")
            return 77
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    t0 = time.monotonic()
    globals()["case_" + a.case](a)
    print(f"{a.case}: {time.monotonic() - t0:.1f} s, {len(FAILS)} failed")
    if FAILS:
        print("FAILED:\n  " + "\n  ".join(FAILS))
        return 1
    shutil.rmtree(a.work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
