#!/usr/bin/env python3
"""Hardware-in-the-loop e2e tests (ctest labels `dds;e2e`, domains 210-219): the vehicle side
exactly as on the vehicle (uuv_thruster_driver --backend serial with arming, uuv_depth_sensor
--backend serial with its Kalman filter, the controller) against uuv_vehicle_emulator (the ESC
bridge and the pressure sensor on pseudo-terminals around the simulator's plant).

  python3 e2e_hil.py CASE --bin BUILD/bin --repo REPO --domain N [--keep DIR]

Cases:
  hil_launch_mission   configs/launch/hil.yaml with uuv_launch (paths moved into the test
                       directory; secured as shipped, the launcher makes the keystore there):
                       the demo mission completes, every leg bounded (LEG_BOUND_M), the
                       ESC line shows only neutral pulses until the driver reported armed.
  hil_driver_killed    the driver is killed (SIGKILL) mid-dive: the emulated ESCs go neutral
                       (0 N) within two deadlines of the last $PWM sentence and stay neutral.
Every process started is cleaned up (Stack of e2e.py; uuv_launch stops its services).
"""
import json
import os
import re
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from e2e import Failure, Skip, Stack, check, launch_text, run_cases, read_csv  # noqa: E402
from hil_truth import truth  # noqa: E402
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "security"))
import stack_keystore  # noqa: E402

CASES = {}
# Every leg's TRUE tracking error — max |z - z_d| of the emulator's plant depth (the water,
# which the vehicle side never sees) against the plan — within LEG_BOUND_M (the 5 mm),
# and the planner's figure (its report's max_depth_err_m, taken on the published estimate, so
# it carries the filter's noise: 0.9 mm RMS, 3 mm peaks) within EST_LEG_BOUND_M. Both are
# judged only while the loop kept real time: no plant step of the emulator and no tick of the
# depth sensor more than 10 ms late (the "overruns" of their summaries). A stall of the
# machine (other jobs; it starves even SCHED_FIFO threads) freezes the emulated water and
# bunches the readings: at 0.8 m/s a 12 ms stall alone moved a leg's error by 5 mm
# (measured). Then the run reports the late steps, makes every check that does not depend on
# real time, and exits 77 (skipped, with that reason): a looser bound is never passed in the
# 5 mm one's place. Override with UUV_HIL_LEG_BOUND_M / UUV_HIL_EST_LEG_BOUND_M. Measured
# (10 runs, a new goal planned from the reference): true 1.0-2.9 mm per leg (worst: leg 1,
# from the surface), the planner's 3.9-5.3 mm; before (from the measured state): true
# 1.4-6.2 mm, the planner's 3.0-8.3 mm.
LEG_BOUND_M = float(os.environ.get("UUV_HIL_LEG_BOUND_M", "0.005"))
EST_LEG_BOUND_M = float(os.environ.get("UUV_HIL_EST_LEG_BOUND_M", "0.008"))
REALTIME_OVERRUNS = 0    # emulator plant steps + depth-sensor ticks more than 10 ms late
ESTIMATOR_V_RMS_MPS = 0.03  # the model-based filter: ~6 mm/s; the old constant-acceleration one: ~94 mm/s
ARM_DELAY_S = 2.0     # hil.yaml's --arm-delay


def case(fn):
    CASES[fn.__name__] = fn
    return fn


def hil_launch_file(args, tmp):
    """configs/launch/hil.yaml with every path made absolute and every output in tmp."""
    cfg = os.path.join(os.path.abspath(args.repo), "configs")
    text = launch_text(args, "hil.yaml", [
        ("${launch_dir}/../../recordings", tmp),
        ("${launch_dir}/../", cfg + "/"),
        ("vehicle: ../vehicles/", f"vehicle: {cfg}/vehicles/"),
        ("profiles: ../dds/", f"profiles: {cfg}/dds/"),
        ("mission: ../missions/", f"mission: {cfg}/missions/"),
        ("/tmp/uuv-hil-", os.path.join(tmp, "dev-")),
        ('--mission, "${mission}"]', f'--mission, "${{mission}}", --report, "{tmp}/mission.json"]'),
        ("--pwm-log,", f'--trace, "{tmp}/emulator_trace.csv", --pwm-log,'),
        # secured as shipped; the launcher makes the keystore in tmp instead of the repository
        ("keystore: ../../keystore", f"keystore: {tmp}/keystore"),
    ])
    path = os.path.join(tmp, "hil.yaml")
    with open(path, "w") as f:
        f.write(text)
    return path


def export(args, mcap, topic, tmp):
    out = os.path.join(tmp, topic.replace("/", "_") + ".csv")
    r = subprocess.run([os.path.join(args.bin, "uuv_bag"), "export", mcap, "--topic", topic, "--csv", out],
                       capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        raise Failure(f"uuv_bag export {mcap} --topic {topic}: exit {r.returncode}: {r.stderr.strip()}")
    return read_csv(out)


def estimator_errors(args, tmp):
    """Published states and setpoints (recording) against the emulator's plant (hil_truth.py)."""
    mcap = os.path.join(tmp, "latest.mcap")
    est = truth(read_csv(os.path.join(tmp, "emulator_trace.csv")), read_csv(os.path.join(tmp, "hil_pwm.csv")),
                export(args, mcap, "uuv/depth_setpoint", tmp), export(args, mcap, "uuv/vehicle_state", tmp))
    check(est["n"] > 1000, f"{est['n']} published states matched to the plant trace")
    return est


def pulses(row):
    return [int(v) for k, v in row.items() if k.startswith("us_")]


def hil_keystore(args, tmp):
    """The keystore the copied hil.yaml points at (tmp/keystore), made here so that the
    depth sensor's force-input grant can be added when the policy lacks it
    (tests/security/stack_keystore.py); uuv_launch then checks it."""
    try:
        return stack_keystore.make([os.path.join(args.bin, "uuv_keys")], args.repo, os.path.join(tmp, "keystore"), tmp)
    except stack_keystore.KeystoreError as e:
        raise Failure(str(e))


@case
def hil_launch_mission(args, tmp):
    """uuv_launch hil.yaml: the demo mission completes, legs within LEG_BOUND_M, arming before thrust."""
    launch = hil_launch_file(args, tmp)
    hil_keystore(args, tmp)  # where the launch file's keystore now points: checked, not made
    log_path = os.path.join(tmp, "launch.log")
    with open(log_path, "wb") as log:
        p = subprocess.Popen([os.path.join(args.bin, "uuv_launch"), launch, "--bin-dir", args.bin,
                              "--domain", str(args.domain)], stdout=log, stderr=subprocess.STDOUT,
                             stdin=subprocess.DEVNULL, start_new_session=True)
        try:
            rc = p.wait(timeout=240)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGTERM)
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
            rc = None
    text = open(log_path, errors="replace").read()
    tail = "\n".join("    " + l for l in text.splitlines()[-40:])
    check(rc == 0, f"uuv_launch hil.yaml: the mission completed (exit {rc})\n{tail}")
    with open(os.path.join(tmp, "mission.json")) as f:
        rep = json.load(f)
    late = {}
    for name in ("vehicle_emulator", "depth_sensor"):
        m = re.search(r"\[" + name + r" *\].*summary:.*overruns (\d+)", text)
        check(m is not None, f"the {name}'s summary counts its overruns")
        late[name] = int(m.group(1))
    overruns = sum(late.values())
    realtime = overruns <= REALTIME_OVERRUNS
    late_text = (f"late by > 10 ms: {late['vehicle_emulator']} emulator plant steps, "
                 f"{late['depth_sensor']} depth-sensor ticks")
    print(f"  {late_text}: " + ("real time kept" if realtime else
          f"real time NOT kept (> {REALTIME_OVERRUNS}: the machine is loaded); the "
          f"{LEG_BOUND_M * 1e3:.0f} / {EST_LEG_BOUND_M * 1e3:.0f} mm bounds cannot be judged"))
    worst = 0.0
    for i, leg in enumerate(rep["legs"]):
        err = leg["max_depth_err_m"]
        worst = max(worst, err)
        print(f"  leg {i + 1}: target {leg.get('target_m')} m, max |z - setpoint| {err * 1e3:.2f} mm, "
              f"arrival {leg['actual_s']:.2f} s (plan {leg['planned_s']:.2f} s)")
        check(leg["done"], f"leg {i + 1} done")
        if realtime:
            check(err <= EST_LEG_BOUND_M,
                  f"leg {i + 1} planner's depth error {err * 1e3:.2f} mm <= {EST_LEG_BOUND_M * 1e3:.0f} mm")
    print(f"  worst leg, the planner's figure (on the estimate): {worst * 1e3:.2f} mm")
    est = estimator_errors(args, tmp)
    print(f"  estimator vs the emulator's true plant state ({est['n']} states after 3 s): depth RMS "
          f"{est['z_rms'] * 1e3:.2f} mm (max {est['z_max'] * 1e3:.2f}), velocity RMS {est['v_rms'] * 1e3:.1f} mm/s "
          f"(max {est['v_max'] * 1e3:.1f})")
    goals = [int(leg["goal_id"]) for leg in rep["legs"]]
    true_legs = [est["true_err"].get(g) for g in goals]
    print("  true tracking error per leg (the emulator's depth against the plan): " +
          " / ".join("-" if e is None else f"{e * 1e3:.2f}" for e in true_legs) + " mm (goal 5 mm: " +
          ("met" if all(e is not None and e <= 0.005 for e in true_legs) else "NOT met") + ")")
    for i, e in enumerate(true_legs):
        check(e is not None, f"leg {i + 1}: states matched to the plant trace")
        if realtime:
            check(e <= LEG_BOUND_M, f"leg {i + 1} true tracking error {e * 1e3:.2f} mm <= {LEG_BOUND_M * 1e3:.0f} mm")
    if realtime:
        check(est["v_rms"] <= ESTIMATOR_V_RMS_MPS,
              f"estimator velocity RMS {est['v_rms'] * 1e3:.1f} mm/s <= {ESTIMATOR_V_RMS_MPS * 1e3:.0f} mm/s")
    check("vehicle-model prediction" in text, "the depth sensor predicted with the vehicle model (force known)")
    # The vehicle side really ran on the serial lines.
    check(re.search(r"serial backend: .*dev-\S*esc", text) is not None, "the driver used its serial backend on the emulator's ESC pty")
    check("summary:" in text and "$PWM frames" in text, "the emulator printed its summary")
    # Arming before thrust: every $PWM sentence that arrived before the driver's
    # thruster_status said armed is all-neutral, and thrust follows.
    pwm = read_csv(os.path.join(tmp, "hil_pwm.csv"))
    check(len(pwm) > 1000, f"{len(pwm)} $PWM sentences arrived on the ESC line")
    status = export(args, os.path.join(tmp, "latest.mcap"), "uuv/thruster_status", tmp)
    armed = [int(r["publish_time_ns"]) for r in status if r.get("armed", "").strip().lower() in ("1", "true")]
    check(armed, f"the driver reported armed ({len(status)} thruster_status samples)")
    t_armed = min(armed)
    before = [r for r in pwm if int(r["wall_ns"]) < t_armed]
    after = [r for r in pwm if int(r["wall_ns"]) >= t_armed]
    neutral_before = all(all(u == 1500 for u in pulses(r)) for r in before)
    check(len(before) >= 100 and neutral_before,
          f"{len(before)} sentences before armed, all neutral (1500 us) — {ARM_DELAY_S} s arm delay at 100 Hz")
    first_thrust = next((r for r in after if any(u != 1500 for u in pulses(r))), None)
    check(first_thrust is not None, "thrust pulses after arming")
    print(f"  first non-neutral sentence: seq {first_thrust['seq']}, "
          f"{(int(first_thrust['wall_ns']) - int(pwm[0]['wall_ns'])) / 1e9:.2f} s after the first sentence")
    bad = [r for r in pwm if int(r["wall_ns"]) < t_armed and any(u != 1500 for u in pulses(r))]
    check(not bad, "no thrust before arming")
    if not realtime:
        raise Skip(f"real time was not kept ({late_text}): the {LEG_BOUND_M * 1e3:.0f} mm true and "
                   f"{EST_LEG_BOUND_M * 1e3:.0f} mm planner's per-leg bounds and the estimator's velocity "
                   f"RMS were not judged; every other check passed")


@case
def hil_driver_killed(args, tmp):
    """SIGKILL of the driver mid-dive: neutral (0 N) within two deadlines, and it stays."""
    # 100 Hz, deadline 10 periods = 100 ms; the emulated bridge's neutral-on-silence is 0.1 s
    s = Stack(args, tmp, deadline_periods=10.0)
    deadline_s = s.deadline_periods / s.rate
    cfg = os.path.join(os.path.abspath(args.repo), "configs")
    esc, prs = os.path.join(tmp, "esc"), os.path.join(tmp, "pressure")
    trace, pwm_log = os.path.join(tmp, "emulator_trace.csv"), os.path.join(tmp, "hil_pwm.csv")
    driver_cfg, sensor_cfg = f"{cfg}/vehicle/driver.yaml", f"{cfg}/vehicle/depth_sensor.yaml"
    m = os.path.join(cfg, "missions/demo.yaml")
    try:
        s.start("vehicle_emulator", "uuv_vehicle_emulator",
                ["--driver-config", driver_cfg, "--sensor-config", sensor_cfg, "--esc-link", esc,
                 "--sensor-link", prs, "--trace", trace, "--pwm-log", pwm_log, "--esc-timeout", "0.1"])
        s.wait_for_log("vehicle_emulator", "pressure_sensor:", 30)
        s.start("depth_sensor", "uuv_depth_sensor", ["--backend", "serial", "--device", prs,
                                                      "--sensor-config", sensor_cfg])
        s.start("thruster_driver", "uuv_thruster_driver",
                ["--backend", "serial", "--driver-config", driver_cfg, "--device", esc, "--arm",
                 "--arm-delay", "0.5"])
        s.start("controller", "uuv_controller")
        s.start("trajectory_generator", "uuv_trajectory_generator")
        s.start("mission_planner", "uuv_mission_planner", ["--mission", m])
        # Mid-dive: the first leg (0 -> 4 m) past 2 m, from the emulator's own trace.
        end = time.time() + 120
        depth = 0.0
        while time.time() < end:
            rows = read_csv(trace) if os.path.exists(trace) else []
            full = [r for r in rows if r.get("age_s")]  # the file is written as it goes
            depth = float(full[-1]["z"]) if full else 0.0
            if depth > 2.0:
                break
            if s.procs["mission_planner"].poll() is not None:
                raise Failure(f"the planner ended before the dive\n{s.tail('mission_planner')}")
            time.sleep(0.1)
        check(depth > 2.0, f"the vehicle dives on the emulated ESCs (depth {depth:.2f} m)")
        s.kill("thruster_driver")
        print("  killed the thruster driver (SIGKILL)")
        time.sleep(1.5)
    finally:
        s.stop_all()
    pwm = read_csv(pwm_log)
    steps = read_csv(trace)
    check(pwm and steps, f"{len(pwm)} $PWM sentences, {len(steps)} plant steps")
    t_last = float(pwm[-1]["t_s"])
    check(any(u != 1500 for u in pulses(pwm[-1])) or any(any(u != 1500 for u in pulses(r)) for r in pwm[-20:]),
          "the driver was thrusting just before it was killed")
    after = [r for r in steps if float(r["t_s"]) > t_last]
    check(after, "plant steps after the last sentence")
    first_neutral = next((r for r in after if r["neutral"] == "1"), None)
    check(first_neutral is not None, "the ESCs went neutral after the driver died")
    gap = float(first_neutral["t_s"]) - t_last
    print(f"  last $PWM sentence at {t_last:.3f} s, neutral at {float(first_neutral['t_s']):.3f} s: "
          f"{gap * 1e3:.1f} ms (deadline {deadline_s * 1e3:.0f} ms)")
    check(gap <= 2 * deadline_s, f"neutral {gap * 1e3:.1f} ms after the last sentence <= two deadlines "
          f"({2 * deadline_s * 1e3:.0f} ms)")
    rest = [r for r in after if float(r["t_s"]) >= float(first_neutral["t_s"])]
    check(all(r["neutral"] == "1" and float(r["u"]) == 0.0 for r in rest),
          f"0 N on every one of the {len(rest)} steps from then on")
    check("no valid $PWM sentence" in s.log("vehicle_emulator"), "the emulator logged the silence")


if __name__ == "__main__":
    sys.exit(run_cases(CASES, "uuv-e2e-hil"))
