#!/usr/bin/env python3
"""DDS-Security with the real stack (uuv_launch of sim.yaml, a short dive).

  e2e_secure.py CASE --bin build/bin --repo . --work DIR --domain N

CASE:
  rogue_other_ca     (a) identity from another CA (its permissions signed by the real
                         permissions CA, so only authentication can stop it)
  rogue_no_grant     (b) a valid identity (the recorder's) whose permissions do not allow
                         publishing uuv/thrust_command
  rogue_self_signed  (c) permissions granting thrust_command signed by its own identity key
                         (the CVE-2023-24010 pattern)
  rogue_open         (d) no security at all
  open_control       the (d) rogue against the OPEN stack: its samples DO reach the
                     simulator (so the rogue checks can fail)
  ownership          open stack, a foreign writer with LOWER strength: applied only while the
                     owner is silent (switches <= 2 x (deadline misses + 1)); then one with
                     HIGHER strength: obeyed (so the check can fail)
  cert_errors        a service exits with the file named for a missing, expired, not yet
                     valid certificate, a world-readable key, one CA for both roles
  capture            tcpdump on lo: the vehicle id and the goal depth never in clear in a UDP
                     payload of the secured run, present in the open run
  standby            sim_standby.yaml secured: kill -9 and SIGSTOP (1 s, shorter than the participant
                     lease: bench/secure_bench.py STOP_S) of the primary controller
                     at seeded random phases (1 trial each): the dive completes, the standby
                     took over
Every rogue has ownership strength 1000 (above the controller's 100), so only DDS-Security
keeps it away, and announces itself by unicast to the stack's ports (--unicast-discovery: a
secured stack listens on no multicast port), so it is discovered like a peer on the same host. Assertions are on what reached the simulator (its report:
commands_by_writer), never on log lines. Exit 0 pass, 1 fail.
"""
import argparse
import json
import os
import random
import shutil
import signal
import struct
import subprocess
import sys
import time

FAILS = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        FAILS.append(what)


def load_bench(repo):
    sys.path.insert(0, os.path.join(repo, "bench"))
    import secure_bench  # the one implementation of keystore / launch file / run
    return secure_bench


GOAL_DEPTH = 2.3456789  # distinctive double: its 8 bytes are searched in the capture
MISSION = f"""name: security
defaults: {{hold: 1.0, tolerance: 0.05, timeout: 20.0}}
legs:
  - {{depth: {GOAL_DEPTH}, mode: time-optimal}}
"""


def openssl(*args):
    subprocess.run(["openssl", *args], check=True, capture_output=True)


def forge_keystore(case, ks, work):
    """A rogue keystore directory in the layout uuv::dds expects; returns (dir, identity)."""
    rogue = os.path.join(work, "rogue_" + case)
    shutil.rmtree(rogue, ignore_errors=True)
    enc = os.path.join(rogue, "enclaves", "rogue")
    os.makedirs(enc)
    real = lambda *p: os.path.join(ks, *p)
    if case == "rogue_other_ca":
        # Another CA issues the rogue's identity; permissions for its subject granting
        # thrust_command, signed by the REAL permissions CA; the real governance.
        openssl("genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-out", os.path.join(rogue, "ca.key"))
        openssl("req", "-x509", "-new", "-key", os.path.join(rogue, "ca.key"), "-days", "10", "-subj", "/O=uuv-depth/CN=rogue CA",
                "-out", os.path.join(rogue, "identity_ca.pem"))
        openssl("genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-out", os.path.join(enc, "key.pem"))
        openssl("req", "-new", "-key", os.path.join(enc, "key.pem"), "-subj", "/O=uuv-depth/CN=controller",
                "-out", os.path.join(enc, "c.csr"))
        openssl("x509", "-req", "-in", os.path.join(enc, "c.csr"), "-CA", os.path.join(rogue, "identity_ca.pem"),
                "-CAkey", os.path.join(rogue, "ca.key"), "-CAcreateserial", "-days", "5", "-out", os.path.join(enc, "cert.pem"))
        shutil.copy(real("enclaves", "controller", "permissions.p7s"), os.path.join(enc, "permissions.p7s"))
        shutil.copy(real("permissions_ca.pem"), rogue)
        shutil.copy(real("governance.p7s"), rogue)
    elif case == "rogue_no_grant":
        # The recorder's real identity and permissions (subscribe only).
        for f in ("identity_ca.pem", "permissions_ca.pem", "governance.p7s"):
            shutil.copy(real(f), rogue)
        for f in ("cert.pem", "key.pem", "permissions.p7s"):
            shutil.copy(real("enclaves", "recorder", f), enc)
    elif case == "rogue_self_signed":
        # The recorder's real identity; permissions granting thrust_command for its subject,
        # signed with its OWN identity key (a self-signed "permissions CA" made from that key),
        # so they are valid locally and only the peers' check of the signer can stop it.
        shutil.copy(real("identity_ca.pem"), rogue)
        for f in ("cert.pem", "key.pem"):
            shutil.copy(real("enclaves", "recorder", f), enc)
        key = os.path.join(enc, "key.pem")
        own_ca = os.path.join(rogue, "permissions_ca.pem")
        openssl("req", "-x509", "-new", "-key", key, "-days", "5", "-subj", "/O=uuv-depth/CN=recorder", "-out", own_ca)
        xml = open(real("enclaves", "controller", "permissions.xml")).read()
        xml = xml.replace("CN=controller,O=uuv-depth", "CN=recorder,O=uuv-depth")
        with open(os.path.join(enc, "permissions.xml"), "w") as f:
            f.write(xml)
        openssl("smime", "-sign", "-text", "-in", os.path.join(enc, "permissions.xml"), "-out", os.path.join(enc, "permissions.p7s"),
                "-signer", own_ca, "-inkey", key)
        openssl("smime", "-sign", "-text", "-in", real("governance.xml"), "-out", os.path.join(rogue, "governance.p7s"),
                "-signer", own_ca, "-inkey", key)
    for root, _, files in os.walk(rogue):
        for f in files:
            os.chmod(os.path.join(root, f), 0o600)
    return rogue, "rogue"


class Rogue:
    def __init__(self, a, tag, strength, keystore=None, identity=None, duration=25.0):
        self.report = os.path.join(a.work, tag + "_rogue.json")
        env = {k: v for k, v in os.environ.items() if not k.startswith("UUV_")}
        if keystore:
            env["UUV_SECURITY"], env["UUV_SECURITY_IDENTITY"] = keystore, identity
        cmd = [os.path.join(a.bin, "uuv_rogue"), "--domain", str(a.domain), "--vehicle-id", "seamor-1",
               "--profiles", os.path.join(a.repo, "configs", "dds", "profiles.xml"), "--ownership-strength", str(strength),
               "--duration", str(duration), "--report", self.report, "--unicast-discovery"]
        self.log = open(os.path.join(a.work, tag + "_rogue.log"), "w")
        self.p = subprocess.Popen(cmd, env=env, stdout=self.log, stderr=subprocess.STDOUT)

    def finish(self):
        if self.p.poll() is None:
            self.p.send_signal(signal.SIGTERM)
        try:
            self.p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.p.kill()
            self.p.wait()
        self.log.close()
        try:
            return self.p.returncode, json.load(open(self.report))
        except (OSError, ValueError):
            return self.p.returncode, {}


def fly(sb, a, tag, keystore, standby=False, fault=None):
    # The hot-standby runs fly the bench's longer two-leg dive (> 15 s), so that the fault,
    # 5.5-11 s after the launch, always falls inside the dive.
    mission = sb.STANDBY_MISSION if standby else MISSION
    launch, run_dir = sb.make_launch(a.repo, a.work, tag, a.domain, mission, keystore, standby)
    return sb.run_once(a.bin, launch, run_dir, 120.0, fault=fault), run_dir


def sim_writers(run_dir):
    sim = json.load(open(os.path.join(run_dir, "plant_simulator.json")))
    return sim["commands_by_writer"]


def case_rogue(sb, a, ks, case):
    if case == "rogue_open":
        rogue_ks, ident = None, None
    else:
        rogue_ks, ident = forge_keystore(case, ks, a.work)
    rogue = Rogue(a, case, 1000, rogue_ks, ident)
    res, run_dir = fly(sb, a, case, ks)
    rc, rep = rogue.finish()
    cbw = sim_writers(run_dir)
    print(f"stack: {res}\nrogue: rc {rc} {rep}\nsimulator commands_by_writer: {cbw}")
    check(res["ok"], f"{case}: the secured dive completed")
    check(rc in (0, 3) and rep != {}, f"{case}: the rogue ran (rc {rc})")
    if case == "rogue_no_grant":
        check(rc == 3 or rep.get("matched_max") == 0, f"{case}: its writer was refused or never matched")
    else:
        check(rc == 0 and rep.get("written", 0) > 100, f"{case}: the rogue published ({rep.get('written')} commands)")
        check(rep.get("matched_max") == 0, f"{case}: the rogue's writer never matched a reader")
    check(cbw["writers"] == 1, f"{case}: the simulator received commands from exactly 1 writer (got {cbw['writers']})")


def case_open_control(sb, a, ks):
    rogue = Rogue(a, "open_control", 1000)
    res, run_dir = fly(sb, a, "open_control", None)
    rc, rep = rogue.finish()
    cbw = sim_writers(run_dir)
    print(f"stack: {res}\nrogue: rc {rc} {rep}\nsimulator commands_by_writer: {cbw}")
    check(rep.get("matched_max", 0) >= 1, "open stack: the rogue matched a reader")
    check(cbw["writers"] >= 2, f"open stack: the rogue's commands reached the simulator ({cbw['writers']} writers)")


def case_ownership(sb, a, ks):
    weak = Rogue(a, "own_weak", 10)
    res, run_dir = fly(sb, a, "own_weak", None)
    rc, rep = weak.finish()
    cbw = sim_writers(run_dir)
    print(f"weaker: stack {res} rogue {rep} sim {cbw}")
    check(res["ok"], "ownership: dive completed with a weaker foreign writer")
    check(rep.get("matched_max", 0) >= 1 and rep.get("written", 0) > 100, "ownership: the weaker writer matched and published")
    # EXCLUSIVE ownership hands the instance to the weaker writer only while the owner is
    # silent (before the controller's first command, or after the consumer's deadline of
    # 2.5 periods passed without one: a missed requested deadline), and the owner takes it
    # back with its next sample. So every switch of writer pairs with a deadline miss.
    sim = json.load(open(os.path.join(run_dir, "plant_simulator.json")))
    misses = sim.get("deadline_missed_requested", 0)
    counts = sorted(cbw["samples"].values(), reverse=True)
    weak_n = sum(counts[1:])
    print(f"weaker writer's samples {weak_n} of {sum(counts)}, switches {cbw['switches']}, requested deadline misses {misses}")
    check(cbw["switches"] <= 2 * (misses + 1),
          f"ownership: the weaker writer got the instance only when the owner had missed its deadline "
          f"({cbw['switches']} switches, {misses} deadline misses)")
    check(weak_n < counts[0] / 10, f"ownership: the weaker writer's commands are a small minority ({weak_n} of {sum(counts)})")
    strong = Rogue(a, "own_strong", 1000, duration=6.0)
    res, run_dir = fly(sb, a, "own_strong", None)
    strong.finish()
    cbw = sim_writers(run_dir)
    print(f"stronger: stack {res} sim {cbw}")
    check(cbw["writers"] >= 2, f"ownership control: a STRONGER writer is obeyed ({cbw['writers']} writers)")


def pcap_payloads(path):
    """UDP payloads of a pcap file (Ethernet/IPv4 or Linux cooked), no library needed."""
    data = open(path, "rb").read()
    if len(data) < 24:
        return []
    magic = struct.unpack("<I", data[:4])[0]
    endian = "<" if magic in (0xA1B2C3D4, 0xA1B23C4D) else ">"
    linktype = struct.unpack(endian + "I", data[20:24])[0]
    off, out = 24, []
    while off + 16 <= len(data):
        _, _, incl, _ = struct.unpack(endian + "IIII", data[off:off + 16])
        pkt = data[off + 16:off + 16 + incl]
        off += 16 + incl
        l2 = {1: 14, 113: 16, 0: 4}.get(linktype, 14)
        ip = pkt[l2:]
        if len(ip) < 20 or ip[0] >> 4 != 4 or ip[9] != 17:
            continue
        ihl = (ip[0] & 0xF) * 4
        out.append(ip[ihl + 8:])
    return out


def case_capture(sb, a, ks):
    if shutil.which("tcpdump") is None or os.geteuid() != 0:
        print("SKIP: the capture needs tcpdump and root (CAP_NET_RAW)")
        sys.exit(77)
    needles = {"vehicle id": b"seamor-1", "goal depth": struct.pack("<d", GOAL_DEPTH)}
    counts = {}
    for mode, keystore in (("secured", ks), ("open", None)):
        pcap = os.path.join(a.work, f"capture_{mode}.pcap")
        dump = subprocess.Popen(["tcpdump", "-i", "lo", "-U", "-s", "0", "-w", pcap, "udp"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(1.0)
        res, _ = fly(sb, a, "capture_" + mode, keystore)
        time.sleep(0.5)
        dump.send_signal(signal.SIGINT)
        dump.wait(timeout=20)
        payloads = pcap_payloads(pcap)
        counts[mode] = {k: sum(n in p for p in payloads) for k, n in needles.items()}
        print(f"{mode}: {len(payloads)} UDP payloads, with the needle: {counts[mode]}; stack {res['ok']}")
        check(res["ok"], f"capture: {mode} dive completed")
        check(len(payloads) > 1000, f"capture: {mode} run captured ({len(payloads)} UDP payloads)")
    for k in needles:
        check(counts["secured"][k] == 0, f"capture: {k} never in clear in the secured run ({counts['secured'][k]} payloads)")
        check(counts["open"][k] > 0, f"capture: {k} in clear in the open run ({counts['open'][k]} payloads)")


def case_standby(sb, a, ks):
    rng = random.Random(a.seed)
    for kind in ("kill", "stop"):
        delay = rng.uniform(0.5, 6.0)
        res, run_dir = fly(sb, a, "standby_" + kind, ks, standby=True, fault=(kind, delay))
        print(f"{kind} at +{delay:.2f} s: {res}")
        check(res["fault"] == kind, f"standby {kind}: the fault was applied to the primary")
        check(res["ok"], f"standby {kind}: the dive completed")
        check((res["writers"] or 0) == 2 and (res["switches"] or 0) >= 1,
              f"standby {kind}: the standby's commands were applied ({res['writers']} writers, {res['switches']} switches)")


def case_cert_errors(sb, a, ks):
    """A service exits non-zero with the file named, before DDS starts, for each bad identity."""
    keys = os.path.join(a.bin, "uuv_keys")
    bad = os.path.join(a.work, "bad_ks")
    shutil.copytree(ks, bad)
    ctl = os.path.join(bad, "enclaves", "controller")

    def expect(needle, what):
        env = {k: v for k, v in os.environ.items() if not k.startswith("UUV_")}
        p = subprocess.run([os.path.join(a.bin, "uuv_controller"), "--domain", str(a.domain), "--security", bad,
                            "--profiles", os.path.join(a.repo, "configs", "dds", "profiles.xml")],
                           capture_output=True, text=True, timeout=60, env=env)
        out = p.stdout + p.stderr
        check(p.returncode != 0 and needle in out, f"cert: {what}: exit {p.returncode}, names '{needle}'")

    subprocess.run([keys, "add", bad, "controller", "--not-before", "2020-01-01", "--not-after", "2021-01-01"], check=True,
                   capture_output=True)
    expect(os.path.join(ctl, "cert.pem") + " expired", "expired certificate")
    subprocess.run([keys, "add", bad, "controller", "--not-before", "2090-01-01", "--not-after", "2091-01-01"], check=True,
                   capture_output=True)
    expect(os.path.join(ctl, "cert.pem") + " is not valid yet", "not yet valid certificate")
    subprocess.run([keys, "add", bad, "controller"], check=True, capture_output=True)
    os.chmod(os.path.join(ctl, "key.pem"), 0o644)
    expect(os.path.join(ctl, "key.pem") + " is readable by others", "world-readable key")
    os.chmod(os.path.join(ctl, "key.pem"), 0o600)
    shutil.copy(os.path.join(bad, "identity_ca.pem"), os.path.join(bad, "permissions_ca.pem"))
    expect("is the identity CA", "one CA for identity and permissions (CVE-2023-24010)")
    shutil.copy(os.path.join(ks, "permissions_ca.pem"), bad)
    os.unlink(os.path.join(ctl, "cert.pem"))
    expect(os.path.join(ctl, "cert.pem") + " is missing", "missing certificate")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--bin", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--seed", type=int, default=7)
    a = ap.parse_args()
    a.bin, a.repo = os.path.abspath(a.bin), os.path.abspath(a.repo)
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    sb = load_bench(a.repo)
    ks = sb.make_keystore(a.bin, a.repo, a.work)
    if a.case.startswith("rogue_"):
        case_rogue(sb, a, ks, a.case)
    elif a.case == "open_control":
        case_open_control(sb, a, ks)
    elif a.case == "ownership":
        case_ownership(sb, a, ks)
    elif a.case == "capture":
        case_capture(sb, a, ks)
    elif a.case == "cert_errors":
        case_cert_errors(sb, a, ks)
    elif a.case == "standby":
        case_standby(sb, a, ks)
    else:
        print(f"unknown case {a.case}")
        return 2
    print(f"{len(FAILS)} failure(s)")
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
