"""The truth of a HIL run: the published states and setpoints against the water.

uuv_vehicle_emulator's plant trace (--trace CSV: k, t_s, z, v, ... one row per plant step) is
the water, which the vehicle side never sees. Used by tests/e2e/e2e_hil.py (uuv_launch) and
tests/docker/compose_test.py (the hil compose profile), on CSV rows (uuv_bag export).
"""
import bisect


def truth(trace, pwm, setpoints, states, converged_s=3.0):
    """trace: emulator plant-trace rows; pwm: its --pwm-log rows (t_s, wall_ns: the emulator's
    run time against the wall clock); setpoints / states: uuv_bag export rows of
    uuv/depth_setpoint and uuv/vehicle_state. Returns the estimator's errors against the
    plant (states after converged_s of emulator time) and, per goal id, the TRUE tracking
    error: max |z_plant - z_d| over every state stamp that has a setpoint."""
    trace = [r for r in trace if r.get("age_s")]
    offs = sorted(int(r["wall_ns"]) - float(r["t_s"]) * 1e9 for r in pwm)
    off = offs[len(offs) // 2]
    # Plant step k is the water at the emulator's schedule k*dt + c (its t_s column is when the
    # step RAN: after a stall of a few ms, under the 10 ms overrun limit, several steps run at
    # once and t_s would put their depths at the wrong times: a false 2-4 mm "error").
    ks = [int(r["k"]) for r in trace]
    ts = [float(r["t_s"]) for r in trace]
    dt = (ts[-1] - ts[0]) / (ks[-1] - ks[0])
    c = sorted(t - k * dt for t, k in zip(ts, ks))[len(ks) // 2]
    te = [k * dt + c for k in ks]
    ze = [float(r["z"]) for r in trace]
    ve = [float(r["v"]) for r in trace]
    sp = {}  # the setpoint for each stamp: the newest sample of it
    for r in setpoints:
        t = int(r["stamp_ns"])
        if t not in sp or int(r["seq"]) > int(sp[t]["seq"]):
            sp[t] = r
    ez, ev, true_err = [], [], {}
    for r in states:
        t = (int(r["stamp_ns"]) - off) / 1e9
        i = bisect.bisect_left(te, t)
        if i <= 0 or i >= len(te):
            continue
        f = (t - te[i - 1]) / (te[i] - te[i - 1])
        z_true = ze[i - 1] + f * (ze[i] - ze[i - 1])
        if t >= converged_s:  # the estimator's errors once it has converged (tracking: always)
            ez.append(float(r["depth_m"]) - z_true)
            ev.append(float(r["velocity_mps"]) - (ve[i - 1] + f * (ve[i] - ve[i - 1])))
        s = sp.get(int(r["stamp_ns"]))
        if s is not None:
            g = int(s["goal_id"])
            true_err[g] = max(true_err.get(g, 0.0), abs(z_true - float(s["depth_m"])))
    rms = lambda x: (sum(e * e for e in x) / len(x)) ** 0.5 if x else float("nan")
    return {"n": len(ez), "z_rms": rms(ez), "v_rms": rms(ev), "z_max": max(map(abs, ez), default=float("nan")),
            "v_max": max(map(abs, ev), default=float("nan")), "true_err": true_err}
