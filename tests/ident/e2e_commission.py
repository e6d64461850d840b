#!/usr/bin/env python3
"""Commissioning end to end (ctest label `ident;e2e`, lockstep clock, every service a process).

The simulator flies the TRUE vehicle (configs/vehicles/<name>.yaml) with the Bar30-class
sensor model on (--sensor bar30: 2 mm noise, 1 mm quantisation, 80 Hz, then the depth
filter of uuv_depth_sensor), while the planner, generator and controller fly a WRONG guess
(another vehicle's heave parameters in the true file's other sections):

  commission_<vehicle>  1. the identify mission (configs/missions/identify.yaml) flown with
                           the guess and recorded by uuv_bag record;
                        2. uuv_ident on the recording -> identified.yaml + JSON: a and b within
                           5 %, N within 0.3 N or 10 % (whichever is larger), the true values
                           inside the 95 % intervals;
                        3. the 8 m time-optimal descent flown three times against the same true
                           plant + sensor: with the true file, the identified file and the wrong
                           guess. Max depth error (TRUE depth of the simulator's trace vs the
                           recorded setpoint z_d of the same step): identified <= 1.5 x true;
                           the guess's error is printed beside them.
                        The Seamor case also kill -9s a second recorder mid-dive: uuv_ident
                        identifies from what the truncated file holds (scanned, no summary).
  refuse_hold           a recorded hold (no excitation) is refused, exit 1, with the reason;
                        a recording of another vehicle id is refused with the reason.

Sources of the true values (see each vehicle file's header):
  seamor          the seed dissertation, Tables 6.1/6.2: a = 89 kg, b = 52 kg/m, N = 6 N.
  bluerov2        C.-J. Wu, "6-DoF Modelling and Control of a Remotely Operated Vehicle",
                  Flinders University, 2018 (as used by OsloMet-OceanLab/BlueROV2,
                  BlueRov_m_script.m): m = 11.5 kg, Z_wdot = -14.57 kg, Z_w|w| = -36.99 kg/m,
                  W = 112.8 N, B = 114.8 N -> a = 26.07, b = 36.99, N = 2.0.
  bluerov2_heavy  M. von Benzon et al., "An Open-Source Benchmark Simulator: Control of a
                  BlueROV2 Underwater Robot", J. Mar. Sci. Eng. 10(12) 1898, 2022: m = 13.5 kg,
                  added mass 18.68 kg, quadratic heave drag 190 kg/m -> a = 32.18, b = 190;
                  N = 2.0 N assumed (B - W of that model: +2.7 N in sea water, -1.0 N fresh).

  degradation           (a measurement for the README, not a ctest): the demo mission and the
                        8 m descent on the Seamor, perfect states vs --sensor bar30 (5 seeds).

  python3 e2e_commission.py CASE --bin BUILD/bin --repo REPO --domain N [--keep DIR]
  (uses domain N for its flights one after the other; --keep DIR: work there and keep the
  recordings, JSON, traces and logs; a failed case keeps its temporary directory)
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "e2e"))
from e2e import Failure, Recording, Stack, bench_arming, check, mission, read_csv, run_cases  # noqa: E402

TRUE = {"seamor": (89.0, 52.0, 6.0), "bluerov2": (26.07, 36.99, 2.0), "bluerov2_heavy": (32.18, 190.0, 2.0)}
GUESS = {"seamor": "bluerov2", "bluerov2": "seamor", "bluerov2_heavy": "seamor"}
SENSOR = "bar30,seed=%d"
NICE = 10  # services below the recorder: the lockstep loop must not outrun it (see e2e_bag.py)
ARM_DELAY_S = 1.0
VEHICLE_ID = "e2e-1"


def model_file(tmp, base_file, model, name):
    """`base_file` with its model section replaced by (a, b, N)."""
    text = open(base_file).read()
    a, b, n = model

    def repl(m):
        return "model:\n  a: %.17g\n  b: %.17g\n  N: %.17g\n" % (a, b, n)
    out, count = re.subn(r"^model:\n(?:[ \t]+.*\n|[ \t]*#.*\n)+", repl, text, flags=re.M)
    if count != 1:
        raise Failure(f"{base_file}: no model section to replace")
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        f.write(out)
    return path


class Run:
    """One lockstep flight: simulator on `true_file` with the sensor model, the other services
    on `fly_file`, a recorder of `topics`."""

    def __init__(self, args, tmp, domain, tag, true_file, fly_file, mission_file, duration_s,
                 topics, seed, sensor=True, extra_recorders=()):
        a = argparse.Namespace(**vars(args))
        a.domain = domain
        self.dir = os.path.join(tmp, tag)
        os.makedirs(self.dir, exist_ok=True)
        self.s = Stack(a, self.dir, rate=100, clock="lockstep")
        self.tag, self.true_file, self.fly_file = tag, true_file, fly_file
        self.mission, self.duration, self.topics, self.seed = mission_file, duration_s, topics, seed
        self.sensor = sensor
        self.trace = os.path.join(self.dir, "sim.csv")
        self.planner_report = os.path.join(self.dir, "planner.json")
        self.rec = Recording(self.s, "recorder", topics=topics)
        self.extra = [Recording(self.s, n, topics=topics) for n in extra_recorders]

    def start_service(self, name, exe, vehicle, extra=()):
        self.s.vehicle = vehicle
        cmd = [os.path.join(self.s.bin, exe)] + self.s.common(VEHICLE_ID) + bench_arming(exe, extra)
        p = self.s.popen(name, cmd, nice=NICE)
        print(f"  [{self.tag}] started {name} (pid {p.pid}) on {os.path.basename(vehicle)}")

    def fly(self, during=None):
        """Runs the mission to its end; `during(run)` is called once the services run.
        Returns the planner's report."""
        t0 = time.time()
        try:
            self.rec.start()
            for r in self.extra:
                r.start()
            self.start_service("trajectory_generator", "uuv_trajectory_generator", self.fly_file)
            self.start_service("controller", "uuv_controller", self.fly_file)
            sim = ["--duration", str(self.duration), "--trace", self.trace, "--arm", "--arm-delay",
                   str(ARM_DELAY_S)]
            if self.sensor:
                sim += ["--sensor", SENSOR % self.seed]
            self.start_service("plant_simulator", "uuv_plant_simulator", self.true_file, sim)
            # The recorder must hold the whole flight: the goal (after arming) starts it only once
            # the recorder has matched the writers.
            self.rec.wait_matched(self.topics, 60)
            time.sleep(0.5)
            self.start_service("mission_planner", "uuv_mission_planner", self.fly_file,
                               ["--mission", self.mission, "--report", self.planner_report])
            if during:
                during(self)
            rc = self.s.wait("mission_planner", 600)
            check(rc == 0, f"[{self.tag}] the mission completed (planner exit {rc})")
            # --duration bounds the flight; the mission's end ends it (SIGTERM: exit 0)
            if self.s.procs["plant_simulator"].poll() is None:
                self.s.kill("plant_simulator", signal.SIGTERM)
            rc = self.s.procs["plant_simulator"].returncode
            check(rc == 0, f"[{self.tag}] the simulator ended cleanly (exit {rc})")
            time.sleep(0.5)
            rc = self.rec.stop()
            check(rc == 0, f"[{self.tag}] the recorder closed its file (exit {rc})")
        finally:
            self.s.stop_all()
        print(f"  [{self.tag}] {time.time() - t0:.1f} s wall")
        with open(self.planner_report) as f:
            return json.load(f)


def identify(args, rec_path, guess_file, out, vehicle_id=VEHICLE_ID, expect=0):
    cmd = [os.path.join(args.bin, "uuv_ident"), rec_path, "--vehicle-id", vehicle_id, "--vehicle", guess_file,
           "-o", out, "--json"]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    if p.returncode != expect:
        raise Failure(f"uuv_ident exit {p.returncode} (expected {expect}):\n{p.stdout}\n{p.stderr}")
    return (json.loads(p.stdout) if p.stdout.strip().startswith("{") else {}), p.stderr


def check_identified(name, j, truth):
    a, b, n = truth
    tol_n = max(0.3, 0.1 * abs(n))
    check(abs(j["a"] - a) <= 0.05 * a, f"{name}: a = {j['a']:.3f} within 5 % of {a}")
    check(abs(j["b"] - b) <= 0.05 * b, f"{name}: b = {j['b']:.3f} within 5 % of {b}")
    check(abs(j["N"] - n) <= tol_n, f"{name}: N = {j['N']:.3f} within {tol_n:.2g} N of {n}")
    for key, val in (("a_ci", a), ("b_ci", b), ("N_ci", n)):
        lo, hi = j[key]
        check(lo <= val <= hi, f"{name}: true {val} inside the 95 % interval {key} [{lo:.4g}, {hi:.4g}]")


def errors_by_goal(run):
    """{goal_id: [|true depth - z_d|, ...]} over the recorded setpoints (see tracking_error)."""
    truth = {int(r["k"]): float(r["z"]) for r in read_csv(run.trace)}
    out = {}
    for r in run.rec.rows("uuv/depth_setpoint"):
        k = int(round(int(r["stamp_ns"]) / 1e7))
        if int(r["goal_id"]) != 0 and k in truth:
            out.setdefault(int(r["goal_id"]), []).append(abs(truth[k] - float(r["depth_m"])))
    return out


def tracking_error(run):
    """Max and RMS of |true depth - z_d| over the goal's setpoints (goal_id != 0), joined on the
    step: setpoint stamp_ns = k x 10 ms in lockstep, trace row k = the true state of step k."""
    truth = {int(r["k"]): float(r["z"]) for r in read_csv(run.trace)}
    sps = [r for r in run.rec.rows("uuv/depth_setpoint") if int(r["goal_id"]) != 0]
    errs = []
    for r in sps:
        k = int(round(int(r["stamp_ns"]) / 1e7))
        if k in truth:
            errs.append(abs(truth[k] - float(r["depth_m"])))
    if len(errs) < 500:
        raise Failure(f"[{run.tag}] only {len(errs)} setpoints of the goal joined the trace")
    return max(errs), (sum(e * e for e in errs) / len(errs)) ** 0.5, len(errs)


def commission(args, tmp, name, seed, kill_recorder=False):
    true_file = os.path.join(args.repo, f"configs/vehicles/{name}.yaml")
    guess_file = model_file(tmp, true_file, TRUE[GUESS[name]], f"{name}_guess.yaml")
    ident_mission = os.path.join(args.repo, "configs/missions/identify.yaml")
    topics = ["uuv/vehicle_state", "uuv/thrust_command", "uuv/thruster_status", "uuv/depth_setpoint"]
    print(f"{name}: true {TRUE[name]}, guess {TRUE[GUESS[name]]} ({GUESS[name]}'s heave parameters)")

    # 1. The excitation dive with the wrong guess.
    killed = {}

    def kill_mid_dive(run):
        # mid-dive = the planner has reached the 6th of the 10 legs (its status line)
        run.s.wait_for_log("mission_planner", "leg 6/", 300)
        killed["t"] = run.s.kill("recorder_killed", signal.SIGKILL)
        print("  kill -9 of the second recorder at leg 6 of 10")
    dive = Run(args, tmp, args.domain, "identify", true_file, guess_file, ident_mission, 400.0, topics, seed,
               extra_recorders=("recorder_killed",) if kill_recorder else ())
    rep = dive.fly(kill_mid_dive if kill_recorder else None)
    sim_s = sum(l["actual_s"] or 0 for l in rep["legs"])
    print(f"  identify mission flown with the guess: {len(rep['legs'])} legs, {sim_s:.1f} s")

    # 2. Identification.
    identified = os.path.join(tmp, f"{name}_identified.yaml")
    j, _ = identify(args, dive.rec.path, guess_file, identified)
    print(f"  identified: a {j['a']:.3f} {j['a_ci']} b {j['b']:.3f} {j['b_ci']} N {j['N']:.3f} {j['N_ci']} "
          f"rmse {1e3 * j['fit_rmse_m']:.2f} mm, {j['samples']} samples, cond {j['condition_number']:.3g}")
    check_identified(name, j, TRUE[name])
    out = {"vehicle": name, "true": TRUE[name], "guess": TRUE[GUESS[name]], "identified": j}
    if kill_recorder:
        cut = dive.extra[0].path
        jt, _ = identify(args, cut, guess_file, os.path.join(tmp, f"{name}_identified_truncated.yaml"))
        check(jt["index"].startswith("scanned"), f"the kill -9'd recording is read by a scan ({jt['index']})")
        check(jt["samples"] < j["samples"], f"it holds less ({jt['samples']} of {j['samples']} samples)")
        print(f"  truncated: a {jt['a']:.3f} b {jt['b']:.3f} N {jt['N']:.3f}")
        check_identified(name + " (truncated recording)", jt, TRUE[name])
        out["truncated"] = jt

    # 3. The 8 m time-optimal descent with the true, identified and guessed files.
    # (tolerance 0.5 m: the wrong guess settles off the target, but its flight must end too)
    descent = mission(tmp, [{"depth": 8.0, "mode": "time-optimal", "hold": 3.0, "tolerance": 0.5}], "descent.yaml")
    errs = {}
    for i, (label, f) in enumerate((("true", true_file), ("identified", identified), ("guess", guess_file))):
        r = Run(args, tmp, args.domain, f"descent_{label}", true_file, f, descent, 40.0,
                ["uuv/depth_setpoint"], seed)
        r.fly()
        errs[label] = tracking_error(r)
        print(f"  8 m TOT descent, {label} file: max error {1e3 * errs[label][0]:.1f} mm, "
              f"RMS {1e3 * errs[label][1]:.1f} mm ({errs[label][2]} steps)")
    check(errs["identified"][0] <= 1.5 * errs["true"][0],
          f"{name}: identified file's max error {1e3 * errs['identified'][0]:.1f} mm <= 1.5 x the true file's "
          f"{1e3 * errs['true'][0]:.1f} mm (wrong guess: {1e3 * errs['guess'][0]:.1f} mm)")
    out["descent_max_err_m"] = {k: v[0] for k, v in errs.items()}
    out["descent_rms_err_m"] = {k: v[1] for k, v in errs.items()}
    with open(os.path.join(tmp, "result.json"), "w") as f:
        json.dump(out, f, indent=1)
    print("RESULT " + json.dumps(out))


def commission_seamor(args, tmp):
    commission(args, tmp, "seamor", 11, kill_recorder=True)


def commission_bluerov2(args, tmp):
    commission(args, tmp, "bluerov2", 12)


def commission_bluerov2_heavy(args, tmp):
    commission(args, tmp, "bluerov2_heavy", 13)


def refuse_hold(args, tmp):
    true_file = os.path.join(args.repo, "configs/vehicles/seamor.yaml")
    hold = mission(tmp, [{"depth": 0.5, "mode": "time-optimal", "hold": 20.0}], "hold.yaml")
    r = Run(args, tmp, args.domain, "hold", true_file, true_file, hold, 30.0,
            ["uuv/vehicle_state", "uuv/thrust_command", "uuv/thruster_status"], 21)
    r.fly()
    j, err = identify(args, r.rec.path, true_file, os.path.join(tmp, "hold.yaml.out"), expect=1)
    check(not j.get("ok", True) and "not identifiable" in j.get("reason", ""),
          f"a hold is refused with the reason: {j.get('reason')}")
    check("condition_number" in j, f"the refusal reports the conditioning ({j.get('condition_number')})")
    check(not os.path.exists(os.path.join(tmp, "hold.yaml.out")), "a refused identification writes no file")
    _, err = identify(args, r.rec.path, true_file, os.path.join(tmp, "other.yaml"), vehicle_id="rov-9", expect=1)
    check("no samples of vehicle 'rov-9'" in err and VEHICLE_ID in err,
          f"another vehicle id is refused with the reason: {err.strip().splitlines()[-1]}")


def degradation(args, tmp):
    """Measurement, not a ctest: the seed's scenarios on the Seamor with perfect states and with
    the sensor model (--sensor bar30, 5 seeds): max and RMS of |true depth - z_d| per leg."""
    seamor = os.path.join(args.repo, "configs/vehicles/seamor.yaml")
    demo = os.path.join(args.repo, "configs/missions/demo.yaml")
    tot = mission(tmp, [{"depth": 8.0, "mode": "time-optimal", "hold": 3.0}], "tot8.yaml")
    rows = []
    for mname, mfile, dur in (("demo", demo, 80.0), ("8 m TOT", tot, 40.0)):
        for sensor, seeds in ((False, [0]), (True, [1, 2, 3, 4, 5])):
            per_leg = {}
            for seed in seeds:
                r = Run(args, tmp, args.domain, f"deg_{mname[:4].strip()}_{int(sensor)}_{seed}", seamor, seamor,
                        mfile, dur, ["uuv/depth_setpoint"], seed, sensor=sensor)
                rep = r.fly()
                errs = errors_by_goal(r)
                for leg in rep["legs"]:
                    e = errs.get(int(leg["goal_id"]), [])
                    d = per_leg.setdefault(leg["leg"], {"desc": f"{leg['target_m']:g} m {leg['mode']}",
                                                        "max": [], "rms": []})
                    d["max"].append(max(e) if e else float("nan"))
                    d["rms"].append((sum(x * x for x in e) / len(e)) ** 0.5 if e else float("nan"))
            for leg, d in sorted(per_leg.items()):
                rows.append((mname, leg, d["desc"], sensor, max(d["max"]), sum(d["rms"]) / len(d["rms"])))
    print("| scenario | leg | states | max error [mm] | RMS error [mm] |")
    print("|---|---|---|---|---|")
    for mname, leg, desc, sensor, mx, rms in rows:
        st = "sensor model (bar30, worst of 5 seeds / mean RMS)" if sensor else "perfect"
        print(f"| {mname} | {leg}: {desc} | {st} | {1e3 * mx:.1f} | {1e3 * rms:.1f} |")


CASES = {f.__name__: f for f in (commission_seamor, commission_bluerov2, commission_bluerov2_heavy, refuse_hold,
                                       degradation)}


if __name__ == "__main__":
    sys.exit(run_cases(CASES, "uuv-ident"))
