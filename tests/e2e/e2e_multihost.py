#!/usr/bin/env python3
"""Multi-host end-to-end test (ctest labels `dds;e2e;multihost`, domains 95-99): the vehicle
and the topside computer as two Linux network namespaces joined by a veth pair, UDP only.

  vehicle ns  uuvA-<pid>  10.231.<domain>.1/24  plant simulator (the thrusters, the plant and
                                               the sensor: --trace CSV), controller
  topside ns  uuvB-<pid>  10.231.<domain>.2/24  mission planner, trajectory generator,
                                               recorder (uuv_bag record, when built),
                                               discovery server (case discovery_server)

Transport: configs/dds/profiles_udp.xml (no shared memory, UDPv4 only), one copy per namespace
with the interface whitelist set to that namespace's veth address. Multicast discovery needs
the route 224.0.0.0/4 on the veth (set up here).

Cases
  multicast          SIMPLE (multicast) discovery
  discovery_server   fast-discovery-server -i 0 -l 10.231.<domain>.2 -p 11811 in the topside
                     namespace; every service is a client through ROS_DISCOVERY_SERVER

Both cases: a 10 m descent; mid-leg the link is cut (`ip link set <veth> down` in the vehicle
namespace) for 6 s (longer than the 3 s participant lease, so the peers are really dropped and
must be rediscovered). With the generator on the topside its plan writer loses its
liveliness (lease 1 s) and the controller, still fed with states by the simulator next to it,
goes HOLD: it flies the active plan to its end and holds its end depth. Checked on data (a
recorder in the vehicle namespace, uuv_bag record of uuv/thrust_command; the simulator's
--trace, whose per-step `neutral` is the thrusters' output): the controller's commands go TRACKING -> HOLD within 4.5 s of
the cut in the multicast case (the participant lease of 3 s: Fast DDS 2.9 lets the other
alive writers of a participant mask its dead plan writer until then; through a discovery
server the client keeps the generator for the whole cut, so there the label stays TRACKING
and only the behaviour is checked, measured between the command's DDS source time stamp and
the wall time just before the `ip link` command), no FAILSAFE_NO_STATE while cut (except inside a stall of the simulator process
itself: consecutive states stamped a deadline apart at the source, which a loaded host
causes before, during and after a cut alike), the simulated vehicle flies on towards 10 m
(never back up, never past it) while the link is down, the thrusters stay active (not neutral), and after
`ip link set <veth> up` the commands are TRACKING again and the mission completes.

Requires root and `ip netns` (iproute2); otherwise exits 77 (ctest SKIP_RETURN_CODE). Every
namespace, veth and process is removed in all cases (try/finally).

  python3 e2e_multihost.py CASE --bin BUILD/bin --repo REPO --domain N [--keep DIR]
"""
import argparse
import datetime
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from e2e import Failure, Recording, Stack, bench_arming, check, mission, read_csv, truthy  # noqa: E402

SKIP = 77
CASES = {}


def case(fn):
    CASES[fn.__name__] = fn
    return fn


def sh(*cmd, check_rc=True):
    r = subprocess.run(list(cmd), capture_output=True, text=True, timeout=30)
    if check_rc and r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: exit {r.returncode}: {r.stderr.strip()}")
    return r


class Net:
    """Two namespaces joined by a veth pair; remove() undoes everything create() did."""

    def __init__(self, domain):
        pid = os.getpid()
        self.ns_vehicle, self.ns_topside = f"uuvA-{pid}", f"uuvB-{pid}"
        self.veth_vehicle, self.veth_topside = f"uva{pid}"[:15], f"uvb{pid}"[:15]
        self.ip_vehicle, self.ip_topside = f"10.231.{domain}.1", f"10.231.{domain}.2"
        self.created = []

    def create(self):
        for ns in (self.ns_vehicle, self.ns_topside):
            sh("ip", "netns", "add", ns)
            self.created.append(ns)
        sh("ip", "link", "add", self.veth_vehicle, "netns", self.ns_vehicle, "type", "veth",
           "peer", "name", self.veth_topside, "netns", self.ns_topside)
        for ns, dev, ip in ((self.ns_vehicle, self.veth_vehicle, self.ip_vehicle),
                            (self.ns_topside, self.veth_topside, self.ip_topside)):
            sh("ip", "-n", ns, "link", "set", "lo", "up")
            sh("ip", "-n", ns, "addr", "add", f"{ip}/24", "dev", dev)
            sh("ip", "-n", ns, "link", "set", dev, "up")
            sh("ip", "-n", ns, "route", "add", "224.0.0.0/4", "dev", dev)
        print(f"  namespaces {self.ns_vehicle} ({self.veth_vehicle} {self.ip_vehicle}) <-> "
              f"{self.ns_topside} ({self.veth_topside} {self.ip_topside})")

    def link(self, up):
        sh("ip", "-n", self.ns_vehicle, "link", "set", self.veth_vehicle, "up" if up else "down")

    def remove(self):
        # Deleting a namespace deletes the veth end inside it, and with it the peer.
        for ns in reversed(self.created):
            sh("ip", "netns", "del", ns, check_rc=False)
        self.created = []


def udp_profiles(repo, tmp, name, *addresses):
    """profiles_udp.xml with the interface whitelist set to `addresses`."""
    with open(os.path.join(repo, "configs/dds/profiles_udp.xml")) as f:
        text = f.read()
    marker = "<!-- UUV_INTERFACE_WHITELIST -->"
    if marker not in text:
        raise Failure(f"profiles_udp.xml has no '{marker}' marker")
    wl = "".join(f"<address>{a}</address>" for a in addresses)
    text = text.replace(marker, f"<interfaceWhiteList>{wl}</interfaceWhiteList>")
    path = os.path.join(tmp, f"profiles_{name}.xml")
    with open(path, "w") as f:
        f.write(text)
    return path


class NsStack(Stack):
    """Stack whose services run in a network namespace with that namespace's profiles."""

    def __init__(self, args, tmp, net, profiles, env, **kw):
        super().__init__(args, tmp, **kw)
        self.net, self.ns_profiles, self.env = net, profiles, env

    def start_in(self, ns, name, exe, extra=(), common=True, sub=()):
        """`exe [sub...] [common options] extra...` in namespace `ns`."""
        log_path = os.path.join(self.tmp, name + ".log")
        log = open(log_path, "ab", buffering=0)
        exe_path = exe if os.path.isabs(exe) else os.path.join(self.bin, exe)
        cmd = [exe_path] + list(sub)
        if common:
            self.profiles = self.ns_profiles[ns]
            cmd += self.common()
        extra = bench_arming(exe, extra)
        cmd += extra
        env = dict(os.environ, FASTRTPS_DEFAULT_PROFILES_FILE=self.ns_profiles[ns], **self.env)
        # `ip netns exec` execs the program: the pid (and process group) is the service's.
        p = subprocess.Popen(["ip", "netns", "exec", ns] + cmd, stdout=log, stderr=subprocess.STDOUT,
                             stdin=subprocess.DEVNULL, start_new_session=True, env=env)
        self.procs[name] = p
        self.logs[name] = log_path
        print(f"  started {name} in {ns} (pid {p.pid}): {os.path.basename(exe_path)} {' '.join(extra)}")
        return p


class NsRecording(Recording):
    """Recording whose recorder runs in a namespace (read back from the shared file system)."""

    def __init__(self, stack, ns, name, topics):
        super().__init__(stack, name=name, topics=topics, options=())
        self.ns = ns

    def start(self, timeout=30):
        extra = ["-o", self.path, "--chunk-duration", str(self.chunk_s), "--topics"] + self.topics
        self.s.start_in(self.ns, self.name, "uuv_bag", extra, sub=["record"])
        self.s.wait_for_log(self.name, "recording", timeout)
        return self


def sim_depth_at(trace_path):
    """Depth of the last complete row of the simulator's trace (None: no row yet)."""
    if not os.path.exists(trace_path):
        return None
    with open(trace_path) as f:
        lines = f.read().splitlines()
    if len(lines) < 2:
        return None
    header = lines[0].split(",")
    for l in reversed(lines[1:]):
        cols = l.split(",")
        if len(cols) == len(header):
            try:
                return float(cols[header.index("z")])
            except ValueError:
                continue
    return None


def run_case(args, tmp, discovery_server):
    net = Net(args.domain)
    rate, deadline_periods = 100, 10.0
    deadline_s = deadline_periods / rate
    cut_s = 6.0
    s = None
    try:
        net.create()
        # With a discovery server, the topside's clients reach the server in their own namespace:
        # Fast DDS 2.9 sends to a server locator that is a local address through loopback, so
        # 127.0.0.1 must be whitelisted there too (without it the topside never discovers).
        topside_wl = [net.ip_topside] + (["127.0.0.1"] if discovery_server else [])
        profiles = {net.ns_vehicle: udp_profiles(args.repo, tmp, "vehicle", net.ip_vehicle),
                    net.ns_topside: udp_profiles(args.repo, tmp, "topside", *topside_wl)}
        env = {}
        if discovery_server:
            env["ROS_DISCOVERY_SERVER"] = f"{net.ip_topside}:11811"
        s = NsStack(args, tmp, net, profiles, env, rate=rate, deadline_periods=deadline_periods)
        print(f"  UDP only, {'discovery server ' + env['ROS_DISCOVERY_SERVER'] if discovery_server else 'multicast discovery'}, "
              f"deadline {deadline_periods:g} periods at {rate} Hz = {deadline_s * 1e3:.0f} ms")
        if discovery_server:
            srv = shutil.which("fast-discovery-server")
            if not srv:
                raise Failure("fast-discovery-server (Debian package fastdds-tools) is not installed")
            # Not through the `fastdds` Python wrapper: 2.9's CLI ignores SIGTERM; the binary is
            # killed with SIGKILL at the end. Its own transports: the server needs no profiles.
            s.start_in(net.ns_topside, "discovery_server", srv,
                       ["-i", "0", "-l", net.ip_topside, "-p", "11811"], common=False)
            s.wait_for_log("discovery_server", "Server is running", 15)
        m = mission(tmp, [{"depth": 10.0, "mode": "energy-saving", "hold": 1.0, "timeout": 90},
                          {"depth": 2.0, "mode": "time-optimal", "hold": 1.0, "timeout": 60}])
        sim_csv = os.path.join(tmp, "sim.csv")
        report = os.path.join(tmp, "mission.json")
        V, T = net.ns_vehicle, net.ns_topside
        # The vehicle's own record of its controller's commands: the link cut does not touch it.
        rec = NsRecording(s, V, "recorder_vehicle", ["uuv/thrust_command"]).start()
        s.start_in(V, "plant_simulator", "uuv_plant_simulator", ["--arm", "--arm-delay", "0.2", "--trace", sim_csv])
        s.start_in(V, "controller", "uuv_controller")
        s.start_in(T, "trajectory_generator", "uuv_trajectory_generator")
        bag = os.path.join(args.bin, "uuv_bag")
        bag_file = os.path.join(tmp, "topside.mcap")
        if os.access(bag, os.X_OK):
            s.start_in(T, "recorder", "uuv_bag", ["-o", bag_file], sub=["record"])
        else:
            print("  (no uuv_bag in the build: the topside runs without the recorder)")
        s.start_in(T, "mission_planner", "uuv_mission_planner", ["--mission", m, "--report", report])

        # Mid-leg: wait until the simulated vehicle is below 3 m (the 10 m leg: still descending).
        end = time.time() + 90
        while (sim_depth_at(sim_csv) or 0) < 3.0 and time.time() < end:
            if s.procs["mission_planner"].poll() is not None:
                break
            time.sleep(0.05)
        z_before = sim_depth_at(sim_csv) or 0
        check(z_before >= 3.0, f"vehicle is mid-descent (simulator trace z = {z_before:.2f} m)")
        cmds = rec.rows("uuv/thrust_command")
        check(bool(cmds) and cmds[-1]["mode"] == "TRACKING",
              f"the vehicle's controller tracks the topside's setpoints (last recorded command "
              f"{cmds[-1]['mode'] if cmds else 'none'})")

        t_cut = time.time()
        net.link(False)
        print(f"  link cut at {datetime.datetime.fromtimestamp(t_cut).strftime('%H:%M:%S.%f')[:-3]}")
        time.sleep(2.5)
        z1 = sim_depth_at(sim_csv)
        time.sleep(2.0)
        z2 = sim_depth_at(sim_csv)
        time.sleep(cut_s - 4.5)
        alive = {n: p.poll() is None for n, p in s.procs.items()}
        t_restore = time.time()
        net.link(True)
        print(f"  link restored after {t_restore - t_cut:.1f} s")
        check(all(alive.values()), f"every service survived the cut: {alive}")
        # HOLD flies the active (energy-saving) plan on: still descending, never past 10 m.
        check(z1 is not None and z2 is not None and z1 - 0.02 <= z2 <= 10.05,
              f"vehicle flies the active plan on towards 10 m while the link is down (simulator z "
              f"{z1:.3f} m -> {z2:.3f} m in 2 s)")
        rc = s.wait("mission_planner", 150)
        check(rc == 0, f"mission completed after the link came back (exit {rc})\n{s.tail('mission_planner')}")
    finally:
        if s is not None:
            if "discovery_server" in s.procs:
                s.kill("discovery_server", signal.SIGKILL)
            s.stop_all()
        net.remove()
        left = sh("ip", "netns", "list", check_rc=False).stdout
        if net.ns_vehicle in left or net.ns_topside in left:
            print(f"WARNING: namespaces left behind: {left}")

    # ---- after the run: the vehicle's recording and traces ---------------------------------
    cmds = rec.rows("uuv/thrust_command")
    t_cut_ns, t_restore_ns = int(t_cut * 1e9), int(t_restore * 1e9)
    src = lambda r: int(r["publish_time_ns"])  # noqa: E731  (the controller's write time)
    before = [r for r in cmds if src(r) < t_cut_ns]
    check(bool(before) and before[-1]["mode"] == "TRACKING",
          f"TRACKING up to the cut (last command before it: {before[-1]['mode'] if before else 'none'})")
    cut = [r for r in cmds if t_cut_ns <= src(r) <= t_restore_ns]
    fs = next((r for r in cut if r["mode"] == "HOLD"), None)
    if discovery_server:
        # Through a discovery server Fast DDS 2.9 keeps the unreachable generator matched and
        # alive at the vehicle for the whole cut (measured: no participant removal, no
        # liveliness change in 6 s): the controller flies the active plan on labelled
        # TRACKING. The vehicle's behaviour is the same (checked above: it flies the plan on);
        # only the label differs, so it is reported, not required.
        print(f"  discovery server: {'HOLD' if fs is not None else 'no HOLD'} during the cut "
              "(the client does not notice the lost generator; the plan is flown either way)")
    else:
        check(fs is not None, "the controller's commands went TRACKING -> HOLD after the cut (the generator's "
                              "participant lease expired)")
    if fs is not None:
        dt = (src(fs) - t_cut_ns) / 1e9
        # The plan writer's liveliness lease is 1 s, but Fast DDS 2.9 lets the other alive
        # writers of the generator's participant mask it until the participant lease (3 s).
        check(dt <= 4.5, f"first HOLD command {dt * 1e3:.0f} ms after the cut (participant lease 3 s; DDS "
                         "source time stamps of the recorded commands)")
    # FAILSAFE_NO_STATE is the controller's correct answer when the simulator itself produced
    # no state for a deadline: on a loaded host its process can stall (measured under a
    # parallel build: consecutive states k, k+1 stamped 180-200 ms apart, before, during and
    # after the cut alike). The cut must not cause one: every FAILSAFE_NO_STATE command while
    # cut must fall in such a stall AT THE SOURCE (consecutive steps answered, their stamps -
    # taken by the simulator at each tick - at least one deadline apart).
    deadline_ns = int(deadline_s * 1e9)
    answered = [r for r in cmds if r["mode"] != "FAILSAFE_NO_STATE" and int(r["state_seq"]) > 0]
    stalls = [(int(a["state_stamp_ns"]), int(b["state_stamp_ns"])) for a, b in zip(answered, answered[1:])
              if int(b["state_step_k"]) == int(a["state_step_k"]) + 1
              and int(b["state_stamp_ns"]) - int(a["state_stamp_ns"]) >= deadline_ns]
    no_state = [r for r in cmds if r["mode"] == "FAILSAFE_NO_STATE"]
    in_stall = lambda t: any(a < t <= b + deadline_ns for a, b in stalls)  # noqa: E731
    unexplained = [r for r in no_state if t_cut_ns <= src(r) <= t_restore_ns and not in_stall(src(r))]
    print(f"  simulator stalls >= one deadline at the source: {len(stalls)} "
          f"({', '.join(f'{(b - a) / 1e6:.0f} ms at {(a - t_cut_ns) / 1e9:+.1f} s' for a, b in stalls) or 'none'}; "
          f"times from the cut); FAILSAFE_NO_STATE commands: {len(no_state)} in the run, "
          f"{sum(1 for r in no_state if t_cut_ns <= src(r) <= t_restore_ns)} while cut")
    check(not unexplained, "the vehicle-side loop (simulator <-> controller, same namespace) kept its states "
                           "while the link was down (no FAILSAFE_NO_STATE command outside a simulator stall: "
                           f"{len(unexplained)} unexplained)")
    lost = sorted({r["mode"] for r in cut} - {"TRACKING", "FAILSAFE_NO_SETPOINT", "HOLD", "FAILSAFE_NO_STATE"})
    check(not lost, f"no other mode while cut (modes while cut {lost or 'ok'})")
    again = [r for r in cmds if src(r) > t_restore_ns and r["mode"] == "TRACKING"]
    check(len(again) > 0, f"TRACKING the topside's setpoints again after the restore ({len(again)} commands)")
    # The simulator's steps on the wall clock: step k is stamped stamp0 + k periods (its
    # realtime grid), and every recorded command names the step and stamp it answers.
    period_ns = int(1e9 / s.rate)
    stamp0 = next((int(r["state_stamp_ns"]) - int(r["state_step_k"]) * period_ns for r in cmds), None)
    check(stamp0 is not None, "the recorded commands name the simulator's steps")
    rows = read_csv(sim_csv)
    t0, t1 = int((t_cut + 0.5) * 1e9), int((t_restore - 0.2) * 1e9)
    during = [r for r in rows if stamp0 is not None and t0 <= stamp0 + int(r["k"]) * period_ns <= t1]
    neutral = sum(1 for r in during if truthy(r["neutral"]))
    # Generous: on a loaded 2-core machine a short command gap (> one 100 ms deadline) can
    # occur at the thrusters when the remote participants' leases expire (~3 s into the cut);
    # they then output neutral for a few steps and resume. The hold is what matters.
    check(len(during) > 100 and neutral <= 0.1 * len(during),
          f"the thrusters kept applying the controller's hold thrust while cut ({len(during)} steps, "
          f"{neutral} neutral)")
    if "recorder" in s.procs:
        check(os.path.exists(bag_file) and os.path.getsize(bag_file) > 0,
              f"the topside recorder wrote {bag_file}")


@case
def multicast(args, tmp):
    """Vehicle and topside namespaces, UDP only, multicast discovery, link cut and restored."""
    run_case(args, tmp, discovery_server=False)


@case
def discovery_server(args, tmp):
    """Same with a discovery server in the topside namespace (ROS_DISCOVERY_SERVER clients)."""
    run_case(args, tmp, discovery_server=True)


def can_run():
    if os.geteuid() != 0:
        return "needs root (network namespaces)"
    if not shutil.which("ip"):
        return "no `ip` (iproute2)"
    probe = f"uuvprobe-{os.getpid()}"
    r = subprocess.run(["ip", "netns", "add", probe], capture_output=True, text=True)
    if r.returncode != 0:
        return f"`ip netns add` is not available here: {r.stderr.strip()}"
    subprocess.run(["ip", "netns", "del", probe], capture_output=True)
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=sorted(CASES))
    ap.add_argument("--bin", required=True)
    ap.add_argument("--repo", required=True)
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--keep", help="keep logs and traces in this directory")
    args = ap.parse_args()
    # ctest's timeout sends SIGTERM: turn it into SystemExit so every finally block (processes,
    # namespaces, veths) still runs.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    why = can_run()
    if why:
        print(f"SKIPPED {args.case}: {why}")
        return SKIP
    tmp = args.keep or tempfile.mkdtemp(prefix=f"uuv-e2e-multihost-{args.case}-")
    os.makedirs(tmp, exist_ok=True)
    print(f"{args.case}: domain {args.domain}, files in {tmp}")
    try:
        CASES[args.case](args, tmp)
    except Failure as e:
        print(f"FAILED: {e}\n(logs and traces kept in {tmp})")
        return 1
    print(f"PASSED {args.case}")
    if not args.keep:
        subprocess.run(["rm", "-rf", tmp])
    return 0


if __name__ == "__main__":
    sys.exit(main())
