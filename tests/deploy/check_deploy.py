#!/usr/bin/env python3
"""Deployment checks (ctest label `deploy`): the container files and the split launch files.

  python3 check_deploy.py CASE --bin BUILD/bin --repo REPO [--domain N]

Cases
  compose         `docker-compose config` of docker/compose.yaml and docker/compose.udp.yaml for
                  no profile, `sim` and `vehicle`; per profile the expected services; compose.yaml
                  secured (every DDS service: UUV_SECURITY=/keystore, the keystore mounted
                  read-only, an identity of the policy), compose.udp.yaml explicitly open; every
                  command is an executable of BUILD/bin (or of the image's packages), every
                  option it passes is in that program's --help, every /opt/uuv/configs path it
                  names is a file of configs/, every bind mount source exists; networking (host
                  + ipc host / bridge + discovery server), restart policy, health checks.
  dockerfile      every COPY source exists; the build stage installs the Makefile's packages
                  minus the test-only ones; the runtime stage's packages (with their
                  dependencies) provide every shared library `ldd` lists for the binaries
                  (.so -> package with `dpkg -S`); binaries missing from the build are skipped.
  profiles_udp    configs/dds/profiles_udp.xml: UDPv4 only, no builtin transports, the
                  whitelist marker, and every QoS profile identical to profiles.xml.
  launch_vehicle  `uuv_launch configs/launch/vehicle.yaml` (log driver + file depth sensor),
                  secured as shipped (the launcher makes the keystore, here in the test's
                  directory with --keystore): all three services run for 8 s and talk (a
                  recorder of the test with the keystore's `recorder` identity: the sensor's
                  states, the controller's commands answering them, the driver's status), a
                  SIGINT stops them (exit 130).
  launch_split    `uuv_launch vehicle_sim.yaml` + `uuv_launch topside.yaml` (two launches, one
                  host, secured as shipped with one keystore: the vehicle side makes it, the
                  topside, create: false, uses it) run the demo mission to completion: the
                  topside's recording holds REACHED for each of the mission's legs and the
                  final state at the last target.

The launch cases check data (recordings, exit codes), never log text (only printed).

Exit 77 (ctest SKIP_RETURN_CODE) when a case cannot run here (no docker-compose, no dpkg).
"""
import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "e2e"))
from e2e import Failure, Recording, Stack, read_csv  # noqa: E402

SKIP = 77
CASES = {}
FAILS = []


def case(fn):
    CASES[fn.__name__] = fn
    return fn


def check(cond, msg):
    print(("  ok: " if cond else "  FAIL: ") + msg)
    if not cond:
        FAILS.append(msg)
    return cond


class Skip(Exception):
    pass


def load_yaml(text):
    try:
        import yaml
    except ImportError:
        raise Skip("python3-yaml is not installed for this interpreter")
    return yaml.safe_load(text)


# ---- compose ------------------------------------------------------------------------------

COMPOSE_FILES = ("docker/compose.yaml", "docker/compose.udp.yaml")
PROFILES = (None, "sim", "vehicle", "hil")
ALWAYS = {"mission_planner", "trajectory_generator", "controller", "recorder"}
PER_PROFILE = {None: set(), "sim": {"plant_simulator"},
               "vehicle": {"thruster_driver_serial", "depth_sensor"},
               "hil": {"vehicle_emulator", "thruster_driver_hil", "depth_sensor_hil"}}
PROFILES_OF = {"docker/compose.udp.yaml": (None, "sim", "vehicle")}  # hil: host network only
CONTAINER_CONFIGS = "/opt/uuv/configs/"
# Programs of the image that are not ours: from Debian packages installed in the runtime stage.
PACKAGE_PROGRAMS = {"fast-discovery-server": "fastdds-tools"}
# DDS-Security in compose.yaml: the keystore mounted here, and each program's identity when
# UUV_SECURITY_IDENTITY does not name one (its participant's name); programs without DDS: None.
KEYSTORE_MOUNT = "/keystore"
DEFAULT_IDENTITY = {"uuv_mission_planner": "mission_planner", "uuv_trajectory_generator": "trajectory_generator",
                    "uuv_controller": "controller", "uuv_plant_simulator": "plant_simulator",
                    "uuv_thruster_driver": "thruster_driver", "uuv_depth_sensor": "depth_sensor",
                    "uuv_bag": "uuv_bag_record", "uuv_vehicle_emulator": None, "fast-discovery-server": None}


def policy_services(args):
    with open(os.path.join(args.repo, "configs", "security", "policy.yaml")) as f:
        return set(load_yaml(f.read())["services"])


def compose_cmd():
    if shutil.which("docker-compose"):
        return ["docker-compose"]
    if shutil.which("docker"):
        r = subprocess.run(["docker", "compose", "version"], capture_output=True, text=True)
        if r.returncode == 0:
            return ["docker", "compose"]
    return None


_help_cache = {}


def bag_in_sources(repo):
    try:
        return "bag" in open(os.path.join(repo, "services/CMakeLists.txt")).read()
    except OSError:
        return False


def program_help(path, sub):
    key = (path, tuple(sub))
    if key not in _help_cache:
        r = subprocess.run([path] + list(sub) + ["--help"], capture_output=True, text=True, timeout=30)
        _help_cache[key] = r.stdout + r.stderr
    return _help_cache[key]


def check_command(args, svc_name, cmd, where):
    exe = cmd[0]
    if exe in PACKAGE_PROGRAMS:
        stages = dockerfile_stages(open(os.path.join(args.repo, "docker/Dockerfile")).read())
        text = open(os.path.join(args.repo, "docker/Dockerfile")).read()
        check(PACKAGE_PROGRAMS[exe] in apt_packages(runtime_stage(stages)[2]) or
              (f"apt-get download {PACKAGE_PROGRAMS[exe]}" in text and f"/opt/uuv/build/bin/{exe}" in text),
              f"{where}: {exe} comes from {PACKAGE_PROGRAMS[exe]}, installed in the runtime stage "
              "(or unpacked in the build stage and copied with build/bin)")
        return
    path = os.path.join(args.bin, exe)
    if exe == "uuv_bag" and not os.access(path, os.X_OK) and not bag_in_sources(args.repo):
        print(f"  ({where}: uuv_bag is not part of this source tree yet: its checks are skipped)")
        return
    if not check(os.access(path, os.X_OK), f"{where}: command {exe} is an executable of the build ({path})"):
        return
    sub = [cmd[1]] if exe == "uuv_bag" and len(cmd) > 1 else []
    text = program_help(path, sub)
    opts = [a.split("=")[0] for a in cmd[1:] if a.startswith("--")]
    unknown = [o for o in opts if not re.search(re.escape(o) + r"(?![A-Za-z0-9-])", text)]
    check(not unknown, f"{where}: every option of {exe} {' '.join(sub)} is in its --help" +
          (f" (unknown: {unknown})" if unknown else f" ({len(opts)} options)"))
    for a in cmd[1:]:
        if a.startswith(CONTAINER_CONFIGS):
            rel = os.path.join("configs", a[len(CONTAINER_CONFIGS):])
            check(os.path.isfile(os.path.join(args.repo, rel)), f"{where}: {a} -> {rel} exists")


@case
def compose(args):
    dc = compose_cmd()
    if not dc:
        raise Skip("neither docker-compose nor `docker compose` is installed (make deps installs docker-compose)")
    ver = subprocess.run(dc + ["version"], capture_output=True, text=True).stdout.splitlines()[:1]
    print(f"  using {' '.join(dc)}: {ver[0] if ver else '?'}")
    for f in COMPOSE_FILES:
        udp = f.endswith(".udp.yaml")
        path = os.path.join(args.repo, f)
        for prof in PROFILES_OF.get(f, PROFILES):
            label = f"{f} [{prof or 'no profile'}]"
            cmd = dc + ["-f", path] + (["--profile", prof] if prof else []) + ["config"]
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=60,
                               env=dict(os.environ, COMPOSE_PROJECT_NAME="uuvcheck"))
            if not check(r.returncode == 0, f"{label}: `{' '.join(dc)} config` accepts it"
                         + ("" if r.returncode == 0 else f": {r.stderr.strip()[-500:]}")):
                continue
            conf = load_yaml(r.stdout)
            services = conf.get("services", {})
            # docker-compose 1.29's `config` prints every service with its `profiles`; select the
            # active ones like `up` does (no profiles = always).
            active = {n for n, s in services.items() if not s.get("profiles") or (prof in s.get("profiles"))}
            expect = ALWAYS | PER_PROFILE[prof] | ({"discovery_server"} if udp else set())
            check(active == expect, f"{label}: services {sorted(active)}")
            if prof == "vehicle":
                check("plant_simulator" not in active, f"{label}: no simulator on the vehicle")
            named_volumes = set((conf.get("volumes") or {}).keys())
            for name in sorted(active):
                s = services[name]
                where = f"{label} {name}"
                command = s.get("command")
                if not check(isinstance(command, list) and command, f"{where}: has a command"):
                    continue
                check_command(args, name, command, where)
                want_restart = "no" if name == "mission_planner" else "on-failure"
                check(str(s.get("restart")) == want_restart, f"{where}: restart {want_restart}")
                hc = (s.get("healthcheck") or {}).get("test") or []
                check(hc[:2] == ["CMD", "uuv-healthcheck"] and len(hc) == 3 and hc[2] == command[0],
                      f"{where}: health check `uuv-healthcheck {command[0]}`")
                check(s.get("init") is True, f"{where}: init (signals reach the service)")
                mounts = {}
                for v in s.get("volumes") or []:
                    src = v.split(":")[0] if isinstance(v, str) else v.get("source")
                    mounts[v.split(":")[1] if isinstance(v, str) else v.get("target")] = v
                    if isinstance(v, str) and v.split(":")[1] == KEYSTORE_MOUNT:
                        continue  # made on the host by uuv_keys / uuv_launch, never in the repository
                    if src.startswith("/"):
                        check(os.path.exists(src), f"{where}: bind mount source {src} exists")
                        if src.rstrip("/").endswith("/configs"):
                            check(os.path.samefile(src, os.path.join(args.repo, "configs")),
                                  f"{where}: {src} is the repository's configs/")
                    else:
                        check(src in named_volumes, f"{where}: named volume {src} is declared")
                env = s.get("environment") or {}
                if isinstance(env, list):
                    env = dict(e.split("=", 1) for e in env)
                identity = env.get("UUV_SECURITY_IDENTITY") or DEFAULT_IDENTITY.get(command[0], "?")
                if udp and identity is not None:
                    check(env.get("UUV_SECURITY") == "", f"{where}: explicitly open (UUV_SECURITY empty: the "
                                                         f"services warn)")
                elif identity is not None:
                    ks = mounts.get(KEYSTORE_MOUNT, "")
                    check(env.get("UUV_SECURITY") == KEYSTORE_MOUNT and isinstance(ks, str) and ks.endswith(":ro"),
                          f"{where}: secured: UUV_SECURITY={env.get('UUV_SECURITY')}, keystore mounted read-only "
                          f"at {KEYSTORE_MOUNT} ({ks or 'not mounted'})")
                    check(identity in policy_services(args), f"{where}: its identity '{identity}' is a service of "
                                                             f"configs/security/policy.yaml")
                prof_file = env.get("FASTRTPS_DEFAULT_PROFILES_FILE", "")
                want_xml = "profiles_udp.xml" if udp else "profiles.xml"
                check(prof_file.endswith("/" + want_xml) and os.path.isfile(
                    os.path.join(args.repo, "configs", prof_file[len(CONTAINER_CONFIGS):])),
                      f"{where}: FASTRTPS_DEFAULT_PROFILES_FILE={prof_file}")
                if "--profiles" in command:
                    check(command[command.index("--profiles") + 1].endswith("/" + want_xml),
                          f"{where}: --profiles {want_xml}")
                if "devices" in s:
                    for d in s["devices"]:
                        inner = d.split(":")[1] if isinstance(d, str) else d.get("target")
                        check(inner in command, f"{where}: mapped device {inner} is the one it opens")
                if not udp:
                    check(s.get("network_mode") == "host" and s.get("ipc") == "host",
                          f"{where}: network_mode host + ipc host (shared memory)")
                else:
                    check("network_mode" not in s and "uuvnet" in (s.get("networks") or {}),
                          f"{where}: on the bridge network uuvnet")
            if udp and "discovery_server" in services:
                ds = services["discovery_server"]
                c = ds["command"]
                ip, port = c[c.index("-l") + 1], c[c.index("-p") + 1]
                check(ds["networks"]["uuvnet"]["ipv4_address"] == ip, f"{label}: server address {ip} is static")
                check(ds.get("stop_signal") == "SIGINT", f"{label}: server stopped with SIGINT")
                for name in sorted(active - {"discovery_server"}):
                    env = services[name].get("environment") or {}
                    check(env.get("ROS_DISCOVERY_SERVER") == f"{ip}:{port}",
                          f"{label} {name}: ROS_DISCOVERY_SERVER={ip}:{port}")
    for extra in ("docker/healthcheck.sh", "docker/Dockerfile", "docker/README.md"):
        check(os.path.isfile(os.path.join(args.repo, extra)), f"{extra} exists")
    hc = os.path.join(args.repo, "docker/healthcheck.sh")
    me = subprocess.Popen(["sleep", "30"])
    try:
        for _ in range(5):  # a loaded machine: give the child a moment to be scheduled
            time.sleep(0.2)
            r = subprocess.run(["sh", hc, "sleep"], capture_output=True, text=True)
            if r.returncode == 0:
                break
    finally:
        me.kill()
        me.wait()
    check(r.returncode == 0, "healthcheck.sh: exit 0 for a running program (sleep)")
    r2 = subprocess.run(["sh", hc, "uuv_no_such_program"], capture_output=True, text=True)
    check(r2.returncode == 1, "healthcheck.sh: exit 1 for a program that does not run")


# ---- Dockerfile ---------------------------------------------------------------------------

def dockerfile_stages(text):
    """[(stage name, [instruction lines joined over continuations])]."""
    lines, cur = [], ""
    for raw in text.splitlines():
        s = raw.strip()
        if not cur and (not s or s.startswith("#")):
            continue
        if s.startswith("#"):
            continue
        cur += (" " if cur else "") + s.rstrip("\\").strip()
        if not s.endswith("\\"):
            lines.append(cur)
            cur = ""
    stages = []
    for l in lines:
        m = re.match(r"FROM\s+(\S+)(?:\s+AS\s+(\S+))?", l, re.I)
        if m:
            stages.append((m.group(2) or m.group(1), m.group(1), []))
        elif stages:
            stages[-1][2].append(l)
    return stages


def runtime_stage(stages):
    """The stage whose packages the image runs on: the last one, or the stage it copies as its
    root file system (`FROM scratch` + `COPY --from=STAGE / /`)."""
    last = stages[-1]
    if last[1] == "scratch":
        for l in last[2]:
            m = re.match(r"COPY\s+--from=(\S+)\s+/\s+/$", l)
            if m:
                return next(st for st in stages if st[0] == m.group(1))
    return last


def apt_packages(instructions):
    pk = []
    for l in instructions:
        for m in re.finditer(r"apt-get install ([^&;]*)", l):
            pk += [w for w in m.group(1).split() if not w.startswith("-")]
    return pk


def makefile_packages(repo):
    text = open(os.path.join(repo, "Makefile")).read()
    m = re.search(r"APT_PACKAGES\s*:=((?:.*\\\n)*.*)", text)
    return m.group(1).replace("\\\n", " ").split()


TEST_ONLY = {"libgtest-dev", "libgmock-dev", "libbenchmark-dev", "python3", "python3-matplotlib",
             "fastdds-tools", "iproute2", "procps", "docker-compose",
             "faketime",  # the skewed-clock tests (tests/e2e/e2e_skew.py)
             "tcpdump",  # the packet capture of the secured run (tests/security)
             "chromium",  # the bridge console's browser test (tests/bridge)
             "cyclonedds-dev", "cyclonedds-tools",  # the Cyclone DDS interop test (tests/interop)
             "clang", "clang-format"}  # the lint tests (tools/check_comma.py, check_format.py)


def ldd_libs(path):
    r = subprocess.run(["ldd", path], capture_output=True, text=True)
    libs = []
    for l in r.stdout.splitlines():
        m = re.search(r"=>\s*(/\S+)", l) or re.match(r"\s*(/\S+)", l)
        if m:
            libs.append(m.group(1))
        elif "not found" in l:
            libs.append("NOTFOUND:" + l.strip())
    return libs


def dpkg_owner(path):
    cands = [path, os.path.realpath(path)]
    for c in list(cands):
        if c.startswith("/usr/lib/"):
            cands.append(c[4:])
        elif c.startswith("/lib/"):
            cands.append("/usr" + c)
    for c in cands:
        r = subprocess.run(["dpkg", "-S", c], capture_output=True, text=True)
        if r.returncode == 0:
            return r.stdout.split(":")[0].strip()
    return None


def depends_closure(pkgs):
    r = subprocess.run(["apt-cache", "depends", "--recurse", "--no-recommends", "--no-suggests",
                        "--no-conflicts", "--no-breaks", "--no-replaces", "--no-enhances"] + list(pkgs),
                       capture_output=True, text=True)
    out = set(pkgs)
    for l in r.stdout.splitlines():
        if l and not l.startswith(" ") and not l.startswith("<"):
            out.add(l.strip().split(":")[0])
        m = re.match(r"\s+\|?(?:Pre)?Depends:\s+(\S+)", l)
        if m and not m.group(1).startswith("<"):
            out.add(m.group(1).split(":")[0])
    return out


@case
def dockerfile(args):
    path = os.path.join(args.repo, "docker/Dockerfile")
    text = open(path).read()
    stages = dockerfile_stages(text)
    names = [s[0] for s in stages]
    root = runtime_stage(stages)
    check(len(stages) in (2, 3) and stages[0][1] == "debian:bookworm" and root[1].startswith("debian:bookworm"),
          f"a build stage and a runtime on debian:bookworm: {[(s[0], s[1]) for s in stages]}")
    build, runtime = stages[0][2], root[2]
    for _, _, ins in stages:
        for l in ins:
            if not l.upper().startswith("COPY") or "--from=" in l:
                continue
            parts = [p for p in l.split()[1:] if not p.startswith("--")]
            for src in parts[:-1]:
                check(os.path.exists(os.path.join(args.repo, src)), f"COPY source {src} exists")
    for l in runtime:
        m = re.match(r"COPY\s+--from=(\S+)\s+(\S+)", l)
        if m:
            check(m.group(1) in names[:-1], f"COPY --from={m.group(1)} names a stage")
    want = [p for p in makefile_packages(args.repo) if p not in TEST_ONLY]
    got = apt_packages(build)
    check(sorted(got) == sorted(want), f"build stage installs the Makefile's packages minus test-only: {got}")
    cm = " ".join(l for l in build if l.startswith("RUN") and "cmake" in l)
    check("-DUUV_BUILD_TESTS=OFF" in cm and "-DCMAKE_BUILD_TYPE=Release" in cm, "Release build without tests")
    check(any(re.match(r"USER\s+(?!root|0\b)\S+", l) for l in stages[-1][2]), "runtime stage runs as a non-root user")
    runtime_pk = apt_packages(runtime)
    print(f"  runtime packages: {' '.join(runtime_pk)}")
    if not shutil.which("dpkg") or not shutil.which("apt-cache") or not shutil.which("ldd"):
        print("  (no dpkg / apt-cache / ldd here: the library coverage part is skipped)")
        return
    for p in runtime_pk:
        r = subprocess.run(["apt-cache", "show", p], capture_output=True, text=True)
        check(r.returncode == 0 and f"Package: {p}" in r.stdout, f"runtime package {p} exists in this Debian")
    closure = depends_closure(runtime_pk)
    print(f"  {len(closure)} packages with the runtime packages' dependencies")
    bins = sorted(f for f in os.listdir(args.bin)) if os.path.isdir(args.bin) else []
    elf = []
    for b in bins:
        p = os.path.join(args.bin, b)
        if os.path.isfile(p) and os.access(p, os.X_OK):
            with open(p, "rb") as f:
                if f.read(4) == b"\x7fELF":
                    elf.append(p)
    # Only what a Release build with -DUUV_BUILD_TESTS=OFF puts into bin (test helpers link more).
    image_bins = [p for p in elf if os.path.basename(p).startswith("uuv_") and
                  os.path.basename(p) not in ("uuv_dds_pingpong", "uuv_thrust_source",
                                               "uuv_cyclone_client", "uuv_inject")]
    expected = ["uuv_mission_planner", "uuv_trajectory_generator", "uuv_controller", "uuv_thruster_driver",
                "uuv_plant_simulator", "uuv_depth_sensor", "uuv_launch", "uuv_goal", "uuv_bag"]
    for e in expected:
        if not os.path.exists(os.path.join(args.bin, e)):
            print(f"  (skipped: {e} is not in {args.bin})")
    extra = [shutil.which("fast-discovery-server")] if shutil.which("fast-discovery-server") else []
    needed = {}
    for p in image_bins + extra:
        for lib in ldd_libs(p):
            if lib.startswith("NOTFOUND:"):
                check(False, f"{os.path.basename(p)}: {lib[9:]}")
                continue
            pkg = dpkg_owner(lib)
            needed.setdefault((pkg, lib), set()).add(os.path.basename(p))
    print(f"  ldd of {len(image_bins) + len(extra)} binaries: {len({l for _, l in needed})} libraries "
          f"from {len({p for p, _ in needed})} packages")
    for (pkg, lib), users in sorted(needed.items(), key=lambda x: (str(x[0][0]), x[0][1])):
        if pkg is None:
            check(False, f"{lib} (used by {', '.join(sorted(users))}) belongs to no Debian package")
            continue
        direct = pkg in runtime_pk
        check(pkg in closure, f"{os.path.basename(lib)} -> {pkg} " +
              ("(installed explicitly)" if direct else "(a dependency of the runtime packages)" if pkg in closure
               else f"NOT installed by the runtime stage (used by {', '.join(sorted(users))})"))


# ---- profiles_udp.xml ---------------------------------------------------------------------

NS = "{http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles}"


def canon(el):
    """Element -> comparable tuple, whitespace and comments ignored."""
    return (el.tag, tuple(sorted(el.attrib.items())), (el.text or "").strip(),
            tuple(canon(c) for c in el if isinstance(c.tag, str)))


@case
def profiles_udp(args):
    base = ET.parse(os.path.join(args.repo, "configs/dds/profiles.xml")).getroot()
    udp_path = os.path.join(args.repo, "configs/dds/profiles_udp.xml")
    udp = ET.parse(udp_path).getroot()
    check("<!-- UUV_INTERFACE_WHITELIST -->" in open(udp_path).read(), "whitelist marker present")

    def qos(root):
        out = {}
        for kind in ("data_writer", "data_reader"):
            for el in root.iter(NS + kind):
                out[el.get("profile_name")] = canon(el)
        return out

    qb, qu = qos(base), qos(udp)
    check(sorted(qb) == sorted(qu), f"same QoS profiles: {sorted(qu)}")
    for name in sorted(qb):
        check(qb.get(name) == qu.get(name), f"QoS profile {name} identical to profiles.xml")
    parts = [p for p in udp.iter(NS + "participant")]
    check(len(parts) == 1 and parts[0].get("profile_name") == "uuv_participant"
          and parts[0].get("is_default_profile") == "true", "one participant profile uuv_participant (default)")
    rtps = parts[0].find(NS + "rtps")
    check(rtps.findtext(NS + "useBuiltinTransports") == "false", "builtin transports (SHM + UDP) disabled")
    ids = [t.text.strip() for t in rtps.iter(NS + "transport_id")]
    descs = {d.findtext(NS + "transport_id"): d.findtext(NS + "type") for d in udp.iter(NS + "transport_descriptor")}
    check(ids and all(descs.get(i) == "UDPv4" for i in ids), f"user transports {ids} are UDPv4 only")
    bp = [p for p in base.iter(NS + "participant")][0]
    for tag in ("leaseDuration", "leaseAnnouncement"):
        check(canon(bp.find(f".//{NS}{tag}")) == canon(rtps.find(f".//{NS}{tag}")), f"same {tag} as profiles.xml")
    # Fast DDS itself must accept the file: a participant of our stack loads it.
    goal = os.path.join(args.bin, "uuv_goal")
    if os.access(goal, os.X_OK):
        r = subprocess.run([goal, "--domain", str(args.domain), "--vehicle-id", "deploy-check", "--profiles", udp_path,
                            "--depth", "1", "--timeout", "1"], capture_output=True, text=True, timeout=60,
                           env=dict(os.environ, FASTRTPS_DEFAULT_PROFILES_FILE=udp_path))
        out = r.stdout + r.stderr
        check("invalid XML" not in out and "profile not found" not in out and r.returncode in (0, 1, 3),
              f"uuv_goal loads profiles_udp.xml (exit {r.returncode}, no answer expected: {out.strip()[-160:]})")


# ---- launch files -------------------------------------------------------------------------

def launch(args, path, tmp, name, domain, keystore):
    """uuv_launch of a secured launch file with `keystore` in place of the file's own (which
    is in the repository)."""
    log = open(os.path.join(tmp, name + ".log"), "wb")
    p = subprocess.Popen([os.path.join(args.bin, "uuv_launch"), path, "--domain", str(domain),
                          "--keystore", keystore],
                         stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                         start_new_session=True, cwd=tmp)
    return p


def wait_started(p, tmp, name, timeout=60):
    """Waits until the launch `name` started its services (its keystore is made and checked)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and p.poll() is None:
        if "[launch] started " in read(tmp, name):
            return
        time.sleep(0.1)
    raise Failure(f"uuv_launch {name} started no service within {timeout} s (exit {p.poll()}):\n"
                  + read(tmp, name)[-2000:])


def stop(p, sig=signal.SIGINT, timeout=20):
    if p.poll() is None:
        try:
            os.killpg(p.pid, sig)
        except ProcessLookupError:
            pass
        try:
            p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    return p.returncode


def read(tmp, name):
    try:
        with open(os.path.join(tmp, name + ".log"), errors="replace") as f:
            return f.read()
    except FileNotFoundError:  # that launch was never started
        return ""


def bag_rows(args, path, topic, tmp):
    """Rows of `topic` in the recording `path` (uuv_bag export)."""
    out = os.path.join(tmp, topic.replace("/", "_") + ".csv")
    r = subprocess.run([os.path.join(args.bin, "uuv_bag"), "export", path, "--topic", topic, "--csv", out],
                       capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        print(f"  uuv_bag export {path} --topic {topic}: exit {r.returncode}: {r.stderr.strip()}")
        return []
    return read_csv(out)


@case
def launch_vehicle(args):
    if not os.access(os.path.join(args.bin, "uuv_launch"), os.X_OK):
        raise Skip("uuv_launch is not built")
    if not os.access(os.path.join(args.bin, "uuv_bag"), os.X_OK):
        raise Skip("uuv_bag is not built (the case records what the services publish)")
    tmp = tempfile.mkdtemp(prefix="uuv-deploy-vehicle-")
    s = Stack(args, tmp)
    keystore = os.path.join(tmp, "keystore")
    # Every vehicle id on the launch's domain (the launch file names its own).
    rec = Recording(s, topics=["uuv/vehicle_state", "uuv/thrust_command", "uuv/thruster_status"],
                    options=["--domain", str(args.domain), "--profiles", s.profiles])
    p = None
    try:
        p = launch(args, os.path.join(args.repo, "configs/launch/vehicle.yaml"), tmp, "vehicle", args.domain,
                   keystore)
        wait_started(p, tmp, "vehicle")
        # The recorder joins the secured domain with the keystore's recorder identity (uuv_bag
        # takes them from the environment, as under uuv_launch).
        os.environ.update(UUV_SECURITY=keystore, UUV_SECURITY_IDENTITY="recorder")
        try:
            rec.start()
        finally:
            del os.environ["UUV_SECURITY"], os.environ["UUV_SECURITY_IDENTITY"]
        time.sleep(8.0)
        alive = p.poll() is None
        rc = stop(p)
        rec.stop()
    except Failure as e:
        check(False, str(e))
        alive, rc = False, None
    finally:
        if p is not None:
            stop(p)
        s.stop_all()
    out = read(tmp, "vehicle")
    check(alive, "uuv_launch vehicle.yaml still runs after 8 s" + ("" if alive else "\n" + out[-2000:]))
    states = bag_rows(args, rec.path, "uuv/vehicle_state", tmp)
    cmds = bag_rows(args, rec.path, "uuv/thrust_command", tmp)
    status = bag_rows(args, rec.path, "uuv/thruster_status", tmp)
    check(len(states) > 300, f"depth_sensor: {len(states)} states recorded in 8 s (100 Hz)")
    seqs = {int(r["seq"]) for r in states}
    answered = [r for r in cmds if int(r["state_seq"]) in seqs]
    check(len(answered) > 100, f"controller: {len(answered)} of {len(cmds)} commands answer a recorded state of "
                               f"the sensor (modes {sorted({r['mode'] for r in cmds})})")
    check(len(status) > 0, f"thruster_driver: {len(status)} thruster status samples recorded")
    check(rc == 130, f"SIGINT stops the launch (exit {rc}, 130 expected; 1 = a required service died)")
    if not FAILS:
        shutil.rmtree(tmp, ignore_errors=True)
    else:
        print(f"  logs kept in {tmp}")


@case
def launch_split(args):
    if not os.access(os.path.join(args.bin, "uuv_launch"), os.X_OK):
        raise Skip("uuv_launch is not built")
    tmp = tempfile.mkdtemp(prefix="uuv-deploy-split-")
    keystore = os.path.join(tmp, "keystore")
    veh = launch(args, os.path.join(args.repo, "configs/launch/vehicle_sim.yaml"), tmp, "vehicle", args.domain,
                 keystore)
    top = None
    rc = None
    vehicle_alive = False
    try:
        wait_started(veh, tmp, "vehicle")  # the vehicle side made the keystore the topside uses
        time.sleep(1.0)
        top = launch(args, os.path.join(args.repo, "configs/launch/topside.yaml"), tmp, "topside", args.domain,
                     keystore)
        try:
            rc = top.wait(timeout=240)
        except subprocess.TimeoutExpired:
            rc = None
        vehicle_alive = veh.poll() is None
    except Failure as e:
        check(False, str(e))
    finally:
        if top is not None:
            stop(top)
        vrc = stop(veh)
    out_t, out_v = read(tmp, "topside"), read(tmp, "vehicle")
    check(rc == 0, f"topside.yaml: the demo mission completed (uuv_launch exit {rc}: the mission planner's, "
                   f"0 = completed)" + ("" if rc == 0 else "\n" + out_t[-2500:]))
    check(vehicle_alive, "vehicle_sim.yaml ran through the whole mission")
    check(vrc == 130, f"SIGINT stops the vehicle launch (exit {vrc})")
    rec = os.path.join(tmp, "recordings")
    if os.access(os.path.join(args.bin, "uuv_bag"), os.X_OK):
        files = sorted(f for f in os.listdir(rec) if f.endswith(".mcap") and f != "latest.mcap") \
            if os.path.isdir(rec) else []
        check(bool(files), f"the topside recorder wrote {rec}: {files}")
        if files:
            path = os.path.join(rec, files[-1])
            legs = mission_depths(os.path.join(args.repo, "configs/missions/demo.yaml"))
            status = bag_rows(args, path, "uuv/goal_status", tmp)
            reached = []
            for r in status:
                if r["state"] == "REACHED" and int(r["goal_id"]) not in [g for g, _ in reached]:
                    reached.append((int(r["goal_id"]), float(r["target_depth_m"])))
            for i, (gid, z) in enumerate(reached):
                print(f"  leg {i + 1}: goal {gid} REACHED at target {z:g} m")
            check([z for _, z in reached] == legs,
                  f"the recording holds REACHED for each leg of demo.yaml in order: {[z for _, z in reached]} "
                  f"(legs {legs})")
            states = bag_rows(args, path, "uuv/vehicle_state", tmp)
            z = float(states[-1]["depth_m"]) if states else float("nan")
            check(bool(states) and abs(z - legs[-1]) <= 0.05,
                  f"last recorded state at {z:.3f} m (last leg {legs[-1]} m, tolerance 5 cm)")
    else:
        print("  (no uuv_bag in the build: the recorder's absence is tolerated, required: false)")
    if not FAILS:
        shutil.rmtree(tmp, ignore_errors=True)
    else:
        print(f"  logs kept in {tmp}")


def mission_depths(path):
    """Target depths of a mission file's legs, in order."""
    return [float(l["depth"]) for l in load_yaml(open(path).read())["legs"]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=sorted(CASES))
    ap.add_argument("--bin", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--domain", type=int, default=97)
    args = ap.parse_args()
    args.bin, args.repo = os.path.abspath(args.bin), os.path.abspath(args.repo)
    print(f"{args.case}: repo {args.repo}, build {args.bin}")
    try:
        CASES[args.case](args)
    except Skip as e:
        print(f"SKIPPED {args.case}: {e}")
        return SKIP
    if FAILS:
        print(f"FAILED {args.case}: {len(FAILS)} check(s)")
        return 1
    print(f"PASSED {args.case}")
    return 0


if __name__ == "__main__":
    # docker-compose's python3-yaml lives in Debian's python3: use it when this one lacks yaml.
    try:
        import yaml  # noqa: F401
    except ImportError:
        if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3") \
                and not os.environ.get("UUV_DEPLOY_REEXEC"):
            os.environ["UUV_DEPLOY_REEXEC"] = "1"
            os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    sys.exit(main())
