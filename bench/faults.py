#!/usr/bin/env python3
"""Fault matrix of the stack (README: Fault matrix), seeded.

For each process and fault kind — `kill -9` (a dead process; the launcher restarts what the
launch file marks `restart: true`) and SIGSTOP ... SIGCONT (a hung process that still holds
its sockets) — N trials, each at a random phase of a dive leg (accelerating, cruising,
braking, holding; the phase times come from the leg's plan, `uuv_design plan`). The stack
runs under uuv_launch from a generated launch file (the services and `restart:` marks of
configs/launch/sim.yaml or vehicle.yaml), a separate observer recorder (never faulted)
records what happened, and per trial the figures are taken from that recording:

  failsafe_ms   fault -> the failsafe the README promises for that process, on DDS data:
                  controller          simulator/driver neutral thrust (uuv/thruster_status.neutral)
                  trajectory_generator  none needed: the controller flies the plan on (HOLD, the
                                        plan flown to its end, only after the 3 s participant
                                        lease; the outages here are shorter)
                  plant_simulator, depth_sensor  controller FAILSAFE_NO_STATE
                  mission_planner     kill: the launch stops (stop_when); stop: none needed
                  recorder            none needed (the dive does not depend on it)
                  thruster_driver     none in software (the ESC bridge's own ~100 ms timeout)
  recovery_ms   restart (kill, launcher) or SIGCONT (stop) -> the loop is whole again
                (commands TRACKING/HOLD and thrust applied, or the driver armed and active)
  leg / mission the leg's and the mission's outcome from the planner's report
  excursion_m   max |z - z_d| from the fault to 3 s after the recovery (z_d: the setpoint
                valid for the state's time among those received by then; the last one
                while the generator is gone)

Sessions: one launch runs a mission of many legs and takes one trial per leg while the
launch lives; a trial that ends the launch (kill -9 of the planner or the simulator) runs in
a session of its own. The vehicle setup (thruster driver + depth sensor replaying the
recorded dive configs/vehicle/dive_pressure.csv: the depth does not follow the thrust) takes
one trial per session and has no leg outcome or meaningful excursion.

  python3 bench/faults.py --bin build/bin [--trials 10] [--seed 1] [--domain 31]
      [--procs controller,...] [--faults kill,stop] [--json out.json] [--check]

--check (ctest: tests/e2e/faults.cmake): exit 1 unless every trial showed the promised
failsafe, recovered, and ended its leg and mission as promised (no timing bound asserted).
"""
import argparse
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "e2e"))
import e2e  # noqa: E402

SIM_PROCS = ["mission_planner", "trajectory_generator", "controller", "plant_simulator", "recorder"]
VEH_PROCS = ["thruster_driver", "depth_sensor"]
ALL_PROCS = SIM_PROCS[:4] + VEH_PROCS + ["recorder"]
EXE = {"mission_planner": "uuv_mission_planner", "trajectory_generator": "uuv_trajectory_generator",
       "controller": "uuv_controller", "plant_simulator": "uuv_plant_simulator", "recorder": "uuv_bag",
       "thruster_driver": "uuv_thruster_driver", "depth_sensor": "uuv_depth_sensor"}
# What the launch files mark restartable (configs/launch/*.yaml `restart: true`) and why not
# the others: the planner would start its mission again at leg 1; the simulator is the vehicle.
RESTART = {"trajectory_generator", "controller", "recorder", "thruster_driver", "depth_sensor"}
PHASES = ["accelerating", "cruising", "braking", "holding"]
LEG_A, LEG_B, HOLD = 2.0, 7.0, 4.0  # clear of the surface (a float-up near it is another matter)
STOP_S = 2.0  # a hung process stays stopped this long


def plan_phases(bin_dir, repo, z0, z1):
    out = subprocess.run([os.path.join(bin_dir, "uuv_design"), "plan", "--json", "--mode", "time-optimal",
                          "--from-depth", str(z0), "--depth", str(z1), "--vehicle",
                          os.path.join(repo, "configs/vehicles/seamor.yaml")],
                         capture_output=True, text=True, check=True).stdout
    p = json.loads(out)
    return {"accelerating": (0.3, max(0.6, 0.6 * p["t1"])), "cruising": (p["t1"] + 0.05, p["t2"] - 0.05),
            "braking": (p["t2"] + 0.05, p["te"] - 0.05), "holding": (p["te"] + 0.4, p["te"] + HOLD - 1.0),
            "te": p["te"], "t1": p["t1"], "t2": p["t2"]}


def phase_at(ph, dt):
    if dt < ph["t1"]:
        return "accelerating"
    if dt < ph["t2"]:
        return "cruising"
    if dt < ph["te"]:
        return "braking"
    return "holding"


def launch_yaml(a, tmp, setup, mission, rec_dir):
    veh = os.path.join(a.repo, "configs/vehicles/seamor.yaml")
    prof = os.path.join(a.repo, "configs/dds/profiles.xml")
    common = '[--domain, "${domain_id}", --vehicle-id, "${vehicle_id}", --vehicle, "${vehicle}", ' \
             '--profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}"'
    svc = []

    def add(name, extra="", restart=None, required=True):
        r = RESTART if restart is None else restart
        lines = [f"  - name: {name}", f"    exec: {EXE[name]}"]
        if name in r:
            lines.append("    restart: true")
        if not required:
            lines.append("    required: false")
        args = common if name != "recorder" else '[record, --domain, "${domain_id}", --vehicle-id, "${vehicle_id}", ' \
            '--profiles, "${profiles}", --clock, "${clock}", --rate, "${control_rate_hz}"'
        lines.append(f"    args: {args}{extra}]")
        svc.append("\n".join(lines))

    add("recorder", f', --output-dir, "{rec_dir}", --chunk-duration, "0.5"', required=False)
    add("mission_planner", f', --mission, "${{mission}}", --report, "{tmp}/planner.json"')
    add("trajectory_generator")
    add("controller")
    if setup == "sim":
        add("plant_simulator", ", --arm, --arm-delay, \"1.0\"")
    else:
        drv = os.path.join(a.repo, "configs/vehicle/driver.yaml")
        csv = os.path.join(a.repo, "configs/vehicle/dive_pressure.csv")
        sen = os.path.join(a.repo, "configs/vehicle/depth_sensor.yaml")
        add("thruster_driver", f', --backend, log, --driver-config, "{drv}", --arm, --arm-delay, "1.0"')
        add("depth_sensor", f', --backend, file, --csv, "{csv}", --sensor-config, "{sen}"')
    # The vehicle setup runs the thruster driver, so the launch must say how its domain is
    # protected: open, as the sim setup, so that both measure recovery on the same transport
    # (docs/security.md; uuv_launch logs the open-domain WARNING).
    security = "security: {mode: open}\n" if setup != "sim" else ""
    text = (f"domain_id: {a.domain}\nvehicle_id: faults-1\nvehicle: {veh}\nprofiles: {prof}\nmission: {mission}\n"
            f"clock: realtime\ncontrol_rate_hz: 100\nstop_when: mission_planner\n{security}services:\n"
            + "\n".join(svc) + "\n")
    return e2e.write(tmp, "faults_launch.yaml", text)


def children(pid):
    out = {}
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            kids = [int(x) for x in f.read().split()]
    except OSError:
        return out
    for k in kids:
        try:
            with open(f"/proc/{k}/cmdline", "rb") as f:
                argv = f.read().split(b"\0")
        except OSError:
            continue
        exe = os.path.basename(argv[0].decode(errors="replace"))
        for name, e in EXE.items():
            if e == exe:
                out[name] = k
    return out


class Session:
    """One uuv_launch of the setup, an observer recorder, and the mission of many legs."""

    def __init__(self, a, setup, n, legs):
        self.a, self.setup, self.n = a, setup, n
        self.tmp = tempfile.mkdtemp(prefix=f"uuv-faults-{setup}{n}-", dir=a.tmp)
        self.stack = e2e.Stack(argparse.Namespace(bin=a.bin, repo=a.repo, domain=a.domain), self.tmp,
                               deadline_periods=2.5)
        self.stack.common = lambda vehicle_id="faults-1": ["--domain", str(a.domain), "--vehicle-id", vehicle_id,
                                                           "--profiles", self.stack.profiles]
        ms = [{"depth": LEG_B if i % 2 == 0 else LEG_A, "mode": "time-optimal", "hold": HOLD, "timeout": 15}
              for i in range(legs)]
        self.mission = e2e.mission(self.tmp, ms, "faults_mission.yaml")
        self.launch = launch_yaml(a, self.tmp, setup, self.mission, os.path.join(self.tmp, "rec"))
        self.rec = e2e.Recording(self.stack, "observer", chunk_s=0.2,
                                 topics=["uuv/vehicle_state", "uuv/thrust_command", "uuv/depth_setpoint",
                                         "uuv/goal_status", "uuv/thruster_status"])

    def start(self):
        self.rec.start()
        self.lp = self.stack.popen("launch", [os.path.join(self.a.bin, "uuv_launch"), self.launch,
                                              "--bin-dir", self.a.bin, "--max-restarts", "100", "--restart-delay", "0.5", "--grace", "3"])
        return self

    def alive(self):
        return self.lp.poll() is None

    def pids(self):
        return children(self.lp.pid)

    def goal_rows(self):
        return self.rec.rows("uuv/goal_status")

    def wait_leg_start(self, k, timeout=60):
        """Wall time [ns] at the recorder of the first ACTIVE status of the session's k-th goal
        (0-based), or None when the launch ended / timeout."""
        end = time.time() + timeout
        while time.time() < end and self.alive():
            ids = []
            for r in self.goal_rows():
                if r["state"] == "ACTIVE" and r["goal_id"] not in [g for g, _ in ids]:
                    ids.append((r["goal_id"], int(r["log_time_ns"])))
            if len(ids) > k:
                return ids[k][1]
            time.sleep(0.1)
        return None

    def stop(self):
        if self.alive():
            os.killpg(self.lp.pid, signal.SIGTERM)
            try:
                self.lp.wait(timeout=20)
            except subprocess.TimeoutExpired:
                pass
        self.stack.stop_all()

    def planner_report(self):
        try:
            with open(os.path.join(self.tmp, "planner.json")) as f:
                return json.load(f)
        except (OSError, ValueError):
            return {}


def first(rows, t_ns, pred):
    for r in rows:
        if int(r["log_time_ns"]) >= t_ns and pred(r):
            return int(r["log_time_ns"])
    return None


def analyse(trial, data):
    """Fills the trial's figures from the observer's rows (data: topic -> rows)."""
    p, tf = trial["proc"], trial["t_fault_ns"]
    tr = trial.get("t_resume_ns") or tf
    cmds, sts, sps = data["uuv/thrust_command"], data["uuv/thruster_status"], data["uuv/vehicle_state"]
    fs = None
    if p == "controller":
        fs = first(sts, tf, lambda r: e2e.truthy(r["neutral"]))
    elif p == "trajectory_generator":
        fs = first(cmds, tf, lambda r: r["mode"] == "HOLD")
    elif p in ("plant_simulator", "depth_sensor"):
        fs = first(cmds, tf, lambda r: r["mode"] == "FAILSAFE_NO_STATE")
    if p in ("mission_planner", "plant_simulator") and trial["fault"] == "kill":
        fs = trial.get("t_launch_end_ns")  # the launch stops: stop_when / a required service died
    trial["failsafe"] = {"controller": "neutral thrust", "trajectory_generator": "none needed (the plan flies on; HOLD after the 3 s participant lease)",
                         "plant_simulator": "launch stops (required)" if trial["fault"] == "kill" else "FAILSAFE_NO_STATE",
                         "depth_sensor": "FAILSAFE_NO_STATE",
                         "mission_planner": "launch stops" if trial["fault"] == "kill" else "none needed",
                         "recorder": "none needed", "thruster_driver": "ESC bridge timeout (hardware)"}[p]
    trial["failsafe_ms"] = (fs - tf) / 1e6 if fs else None
    # Recovery: commands in a tracking mode and thrust applied again, after the restart/resume.
    rec = None
    if p in ("controller", "trajectory_generator", "plant_simulator", "depth_sensor"):
        c = first(cmds, tr, lambda r: r["mode"] == "TRACKING")
        s = first(sts, c or tr, lambda r: not e2e.truthy(r["neutral"]))
        rec = max(c, s) if c and s else None
    elif p == "thruster_driver":
        rec = first(sts, tr, lambda r: e2e.truthy(r["armed"]) and not e2e.truthy(r["neutral"]))
    trial["recovery_ms"] = (rec - tr) / 1e6 if rec else None
    # Excursion: |z - z_d| from the fault to 3 s after the recovery.
    t_end = (rec or tr) + 3_000_000_000
    # z_d(t): the setpoint valid FOR the state's time (setpoints are sent ahead, stamped with
    # the instant they are valid for), among those received by then; the last one when the
    # generator is gone.
    setp = sorted((int(r["stamp_ns"]), int(r["log_time_ns"]), float(r["depth_m"])) for r in data["uuv/depth_setpoint"])
    exc = 0.0
    import bisect
    stamps = [x[0] for x in setp]
    for r in sps:
        t, rx = int(r["stamp_ns"]), int(r["log_time_ns"])
        if not (tf <= rx <= t_end):
            continue
        i = bisect.bisect_right(stamps, t) - 1
        while i >= 0 and setp[i][1] > rx:
            i -= 1
        if i >= 0:
            exc = max(exc, abs(float(r["depth_m"]) - setp[i][2]))
    trial["excursion_m"] = exc


def promised(trial):
    """Did the trial do what the README promises? (failsafe seen, recovered, outcomes)"""
    p, f = trial["proc"], trial["fault"]
    why = []
    # The generator is off the per-period path: an outage shorter than the participant lease
    # (3 s; STOP_S and a restart are shorter) needs no failsafe, the controller flies the plan on.
    needs_fs = p in ("controller", "plant_simulator", "depth_sensor") or \
        (p == "mission_planner" and f == "kill")
    if needs_fs and trial["failsafe_ms"] is None:
        why.append("no failsafe")
    ends = (p in ("mission_planner", "plant_simulator") and f == "kill")
    if ends:
        if trial.get("launch_rc") in (0, None):
            why.append(f"the launch did not fail (rc {trial.get('launch_rc')})")
    else:
        if p in ("controller", "trajectory_generator", "plant_simulator", "depth_sensor", "thruster_driver") \
                and trial["recovery_ms"] is None:
            why.append("no recovery")
        if trial["setup"] == "sim" and trial.get("leg_done") is False:
            why.append("leg not completed")
    return why


def run(a):
    rng = random.Random(a.seed)
    phases = {(LEG_A, LEG_B): plan_phases(a.bin, a.repo, LEG_A, LEG_B),
              (LEG_B, LEG_A): plan_phases(a.bin, a.repo, LEG_B, LEG_A)}
    cells = [(p, f) for p in a.procs for f in a.faults]
    todo = []
    for p, f in cells:
        for i in range(a.trials):
            todo.append({"proc": p, "fault": f, "trial": i, "want_phase": PHASES[(i + rng.randrange(4)) % 4]})
    rng.shuffle(todo)
    todo.sort(key=lambda t: t["proc"] in VEH_PROCS)  # sim setup first, then the vehicle setup
    trials, sessions = [], 0
    while todo:
        setup = "vehicle" if todo[0]["proc"] in VEH_PROCS else "sim"
        batch = []
        ends = lambda t: t["fault"] == "kill" and t["proc"] in ("mission_planner", "plant_simulator")  # noqa: E731
        while todo and (todo[0]["proc"] in VEH_PROCS) == (setup == "vehicle"):
            if batch and ends(todo[0]):
                break  # a trial that ends the launch runs in a session of its own
            batch.append(todo.pop(0))
            if ends(batch[-1]) or len(batch) >= (a.legs_per_session if setup == "sim" else 1):
                break
        sessions += 1
        s = Session(a, setup, sessions, legs=len(batch) + 1).start()
        print(f"session {sessions} ({setup}): {', '.join(t['proc'] + '/' + t['fault'] for t in batch)}", flush=True)
        done = []
        try:
            for k, t in enumerate(batch):
                t["setup"], t["session"], t["leg"] = setup, sessions, k
                t0 = s.wait_leg_start(k, timeout=90)
                if t0 is None:
                    print(f"  {t['proc']}/{t['fault']}: leg did not start (the launch ended: an earlier leg failed?)\n"
                          f"{s.stack.tail('launch', 12)}", flush=True)
                    for u in batch[k:]:  # run them in the next session (once)
                        if not u.get("requeued"):
                            u["requeued"] = True
                            todo.insert(0, u)
                        else:
                            u.setdefault("error", "not run: its session ended early twice")
                            u.setdefault("setup", setup)
                            done.append(u)
                    break
                z0, z1 = (LEG_A, LEG_B) if k % 2 == 0 else (LEG_B, LEG_A)
                if k == 0:
                    z0 = 0.0 if setup == "sim" else z0
                ph = phases[(LEG_A, LEG_B) if k % 2 == 0 else (LEG_B, LEG_A)]
                lo, hi = ph[t["want_phase"]]
                offset = rng.uniform(lo, max(lo, hi))
                # the recorder's view of the leg start lags by up to a chunk + hold-back
                wait = t0 / 1e9 + offset - time.time()
                if wait > 0:
                    time.sleep(wait)
                pid = s.pids().get(t["proc"])
                if pid is None:
                    t["error"] = f"{t['proc']} not running"
                    done.append(t)
                    continue
                t["t_fault_ns"] = time.time_ns()
                t["phase"] = phase_at(ph, (t["t_fault_ns"] - t0) / 1e9)
                if t["fault"] == "kill":
                    os.kill(pid, signal.SIGKILL)
                    if t["proc"] in RESTART:
                        end = time.time() + 30
                        while time.time() < end:
                            np_ = s.pids().get(t["proc"])
                            if np_ and np_ != pid:
                                t["t_resume_ns"] = time.time_ns()
                                break
                            time.sleep(0.01)
                    else:
                        try:
                            t["launch_rc"] = s.lp.wait(timeout=30)
                        except subprocess.TimeoutExpired:
                            t["launch_rc"] = None
                        t["t_launch_end_ns"] = time.time_ns()
                else:
                    os.kill(pid, signal.SIGSTOP)
                    time.sleep(STOP_S)
                    os.kill(pid, signal.SIGCONT)
                    t["t_resume_ns"] = time.time_ns()
                done.append(t)
                if not s.alive():
                    break
            if s.alive() and setup == "sim":
                # let the last leg finish (its outcome is the trial's)
                s.wait_leg_start(len(done), timeout=40)
            elif s.alive():
                time.sleep(5.0)  # the replayed sensor's leg never ends: recovery happens within s
        finally:
            s.stop()
        rep = s.planner_report()
        data = {tp: s.rec.rows(tp) for tp in s.rec.topics}
        # The session's goals in the order they became ACTIVE; a leg is done when its goal
        # reached REACHED (the observer's recording: valid whatever happened to the planner).
        order, reached = [], set()
        for r in data["uuv/goal_status"]:
            if r["state"] == "ACTIVE" and r["goal_id"] not in order:
                order.append(r["goal_id"])
            if r["state"] == "REACHED":
                reached.add(r["goal_id"])
        for t in done:
            if "t_fault_ns" not in t:
                trials.append(t)
                continue
            analyse(t, data)
            t["leg_done"] = (order[t["leg"]] in reached) if t["leg"] < len(order) else False
            if t["setup"] == "vehicle":
                t["leg_done"] = None  # the replayed sensor does not follow the thrust
            t["mission"] = rep.get("outcome")
            t["why_not"] = promised(t)
            trials.append(t)
            if a.json:  # after every session: a long run that is cut short keeps its trials
                with open(a.json, "w") as f:
                    json.dump({"seed": a.seed, "trials": trials, "partial": True}, f, indent=1)
            print(f"  {t['proc']:20s} {t['fault']:4s} {t['phase']:12s} failsafe "
                  f"{fmt(t['failsafe_ms'])} ms, recovery {fmt(t['recovery_ms'])} ms, leg "
                  f"{'done' if t['leg_done'] else 'not done' if t['leg_done'] is False else '-'}, excursion "
                  f"{t['excursion_m']:.3f} m" + (f"  NOT AS PROMISED: {', '.join(t['why_not'])}" if t['why_not'] else ""),
                  flush=True)
    return trials


def fmt(v):
    return f"{v:7.0f}" if v is not None else "      -"


def table(trials, procs, faults):
    def stats(vals):
        v = sorted(x for x in vals if x is not None)
        if not v:
            return "-"
        return f"{v[len(v) // 2]:.0f} ({v[0]:.0f}–{v[-1]:.0f})"
    lines = ["| process | fault | trials | phases (a/c/b/h) | failsafe promised | fault → failsafe ms median (min–max) "
             "| restart/resume → recovered ms median (min–max) | legs completed | max depth excursion m | as promised |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for p in procs:
        for f in faults:
            ts = [t for t in trials if t["proc"] == p and t["fault"] == f and "t_fault_ns" in t]
            errs = [t for t in trials if t["proc"] == p and t["fault"] == f and "t_fault_ns" not in t]
            if not ts and not errs:
                continue
            ph = "/".join(str(sum(1 for t in ts if t.get("phase") == x)) for x in PHASES)
            legs = [t["leg_done"] for t in ts if t.get("leg_done") is not None]
            ok = sum(1 for t in ts if not t["why_not"])
            fsname = ts[0]["failsafe"] if ts else "-"
            kill_end = f == "kill" and p in ("mission_planner", "plant_simulator")
            veh = bool(ts) and all(t["setup"] == "vehicle" for t in ts)
            legs_s = "mission fails (launch stops)" if kill_end else \
                "n/a (replayed dive)" if veh else f"{sum(legs)}/{len(legs)}"
            exc = "n/a" if veh else f"{max((t['excursion_m'] for t in ts), default=0):.3f}"
            lines.append(f"| {p} | {'kill -9' if f == 'kill' else 'SIGSTOP 2 s'} | {len(ts)}"
                         f"{' + ' + str(len(errs)) + ' not run' if errs else ''} | {ph} | {fsname} | "
                         f"{stats([t['failsafe_ms'] for t in ts])} | {stats([t['recovery_ms'] for t in ts])} | {legs_s} | "
                         f"{exc} | {ok}/{len(ts)} |")
    return "\n".join(lines)


def on_sigterm(*_):
    raise KeyboardInterrupt  # run the finally blocks: every process started is stopped


def main():
    signal.signal(signal.SIGTERM, on_sigterm)
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--repo", default=os.path.join(HERE, ".."))
    ap.add_argument("--trials", type=int, default=10)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--domain", type=int, default=31)
    ap.add_argument("--procs", default=",".join(ALL_PROCS))
    ap.add_argument("--faults", default="kill,stop")
    ap.add_argument("--legs-per-session", type=int, default=8)
    ap.add_argument("--tmp", help="keep the sessions' files here")
    ap.add_argument("--json")
    ap.add_argument("--check", action="store_true", help="exit 1 unless every trial was as promised")
    ap.add_argument("--table-from", help="print the table of a --json file and exit")
    ap.add_argument("--reanalyse", action="store_true", help="with --table-from: recompute the figures from the "
                    "observer recordings kept next to the json")
    a = ap.parse_args()
    a.repo = os.path.abspath(a.repo)
    a.procs = a.procs.split(",")
    a.faults = a.faults.split(",")
    if a.table_from:
        with open(a.table_from) as f:
            saved = json.load(f)
        trials = saved["trials"]
        if a.reanalyse:  # the figures again from the kept observer recordings
            base = os.path.dirname(os.path.abspath(a.table_from))
            cache = {}
            for t in trials:
                if "t_fault_ns" not in t:
                    continue
                key = (t["setup"], t["session"])
                if key not in cache:
                    d = next((os.path.join(base, x) for x in os.listdir(base)
                              if x.startswith(f"uuv-faults-{t['setup']}{t['session']}-")), None)
                    st = argparse.Namespace(bin=a.bin, tmp=d, procs={})
                    rec = e2e.Recording(st, "observer", topics=[], options=[])
                    rec.path = os.path.join(d, "observer.mcap")
                    cache[key] = {tp: rec.rows(tp) for tp in ("uuv/vehicle_state", "uuv/thrust_command",
                                                              "uuv/depth_setpoint", "uuv/goal_status",
                                                              "uuv/thruster_status")}
                analyse(t, cache[key])
            with open(a.table_from, "w") as f:
                json.dump(dict(saved, trials=trials), f, indent=1)
        print(table(trials, [p for p in ALL_PROCS if any(t["proc"] == p for t in trials)], a.faults))
        return 0
    a.tmp = a.tmp or tempfile.mkdtemp(prefix="uuv-faults-")
    os.makedirs(a.tmp, exist_ok=True)
    print(f"fault matrix: {len(a.procs)} processes x {a.faults} x {a.trials} trials, seed {a.seed}, "
          f"domain {a.domain}, files in {a.tmp}", flush=True)
    t0 = time.time()
    trials = run(a)
    print(f"\n{len(trials)} trials in {(time.time() - t0) / 60:.1f} min (seed {a.seed}); restartable "
          f"(launch files): {', '.join(sorted(RESTART))}\n")
    print(table(trials, a.procs, a.faults))
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"seed": a.seed, "trials": trials}, f, indent=1)
    bad = [t for t in trials if "t_fault_ns" not in t or t["why_not"]]
    for t in bad:
        print(f"NOT AS PROMISED: {t['proc']} {t['fault']} trial {t['trial']}: "
              f"{t.get('error') or ', '.join(t['why_not'])} (files: {a.tmp})")
    return 1 if (a.check and bad) else 0


if __name__ == "__main__":
    sys.exit(main())
