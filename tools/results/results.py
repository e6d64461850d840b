#!/usr/bin/env python3
"""The results page: runs the benchmarks and measurement scripts and renders docs/results.md.

  results.py --run [--only paper,demo,...] [--bin build-bench/bin] [--netns NAME]
  results.py --render
  results.py --list

--run measures the selected sections (default: every section marked default below), stores
each one's data with its stamp (commit, dirty tree, date, nproc, CPU model, kernel, 1-minute
load average at its start, the exact command) in docs/results.json, keeps the sections it did
not run, and renders. --render only renders: docs/results.md from docs/results.json, and the
marker blocks `<!-- results:NAME -->` ... `<!-- /results:NAME -->` in README.md and docs/*.md
(or the files given with --fill) are replaced by the table NAME (`headline`, or a section
name). A marker that is not closed, or names no table, is an error naming file:line.

The data file holds only summaries (the scripts' full JSON stays in --raw, default
build-bench/results), so it stays small enough to commit.
"""
import argparse
import datetime
import glob
import importlib.util
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import render  # noqa: E402


class MeasurementError(Exception):
    """A section could not be measured; the message says why."""


def sh(cmd):
    return shlex.join(cmd)


def machine_stamp(repo, commit, dirty):
    """The stamp of a section started now."""
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {
        "commit": commit,
        "dirty": dirty,
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "nproc": os.cpu_count(),
        "cpu": cpu,
        "kernel": os.uname().release,
        "loadavg_1min": round(os.getloadavg()[0], 2),
    }


# The outputs of this tool: rewriting them while sections run must not mark the tree dirty.
OUTPUTS = ("docs/results.json", "docs/results.md", "docs/figures")


def git_state(repo):
    """(short commit, dirty) of the tracked files, the results' own outputs excluded."""
    try:
        commit = subprocess.run(["git", "-C", repo, "rev-parse", "--short=10", "HEAD"], capture_output=True,
                                text=True, check=True).stdout.strip()
        excludes = [f":(exclude){p}" for p in OUTPUTS]
        status = subprocess.run(["git", "-C", repo, "status", "--porcelain", "--untracked-files=no", "--", "."]
                                + excludes, capture_output=True, text=True, check=True).stdout
        return commit, bool(status.strip())
    except (OSError, subprocess.CalledProcessError):
        return "unknown", True


class Context:
    def __init__(self, args):
        self.repo = os.path.abspath(args.repo)
        self.bin = os.path.relpath(os.path.abspath(args.bin), self.repo)
        self.raw = os.path.relpath(os.path.abspath(args.raw), self.repo)
        self.figures = os.path.join(self.repo, "docs", "figures")
        self.prefix = ["ip", "netns", "exec", args.netns] if args.netns else []
        self.args = args
        self.commands = []

    def exe(self, name):
        return os.path.join(self.bin, name)

    def raw_file(self, name):
        os.makedirs(os.path.join(self.repo, self.raw), exist_ok=True)
        return os.path.join(self.raw, name)

    def run(self, cmd, timeout, record=True):
        """Runs cmd in the repository (output shown live and returned); raises on a failure."""
        full = self.prefix + cmd
        if record:
            self.commands.append(sh(full))
        print(f"$ {sh(full)}", flush=True)
        lines = []
        try:
            p = subprocess.Popen(full, cwd=self.repo, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        except OSError as e:
            raise MeasurementError(f"{cmd[0]}: {e}")
        t0 = time.time()
        try:
            for line in p.stdout:
                lines.append(line)
                sys.stdout.write("  " + line)
                if time.time() - t0 > timeout:
                    raise subprocess.TimeoutExpired(cmd, timeout)
            p.wait(timeout=max(1.0, timeout - (time.time() - t0)))
        except subprocess.TimeoutExpired:
            p.terminate()
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
            raise MeasurementError(f"`{sh(cmd)}` did not finish within {timeout:g} s")
        out = "".join(lines)
        if p.returncode != 0:
            tail = "".join(lines[-5:]).strip()
            raise MeasurementError(f"`{sh(cmd)}` exited {p.returncode}: {tail}")
        return out

    def load_json(self, path):
        try:
            with open(os.path.join(self.repo, path)) as f:
                return json.load(f)
        except (OSError, ValueError) as e:
            raise MeasurementError(f"{path}: {e}")


# --- sections ------------------------------------------------------------------------------

def measure_paper(ctx):
    out = ctx.run([ctx.exe("uuv_design"), "paper", "--json"], 120)
    try:
        doc = json.loads(out.strip().splitlines()[-1])
    except (ValueError, IndexError) as e:
        raise MeasurementError(f"uuv_design paper --json: not one JSON object ({e})")
    figure = figure_paper(ctx)
    return {"dt": doc.get("dt"), "rows": doc.get("rows", []), "figures": [figure] if figure else []}


def read_csv(path):
    import csv
    with open(path) as f:
        return list(csv.DictReader(f))


def figure_paper(ctx):
    """The seed's 8 m descent planned time-optimal and energy-saving (uuv_design trajectory)."""
    plt = pyplot()
    curves = {}
    for mode in ("time-optimal", "energy-saving"):
        path = ctx.raw_file(f"trajectory_{mode}.csv")
        ctx.run([ctx.exe("uuv_design"), "trajectory", "--mode", mode, "--depth", "8", "--csv", path], 60)
        curves[mode] = read_csv(os.path.join(ctx.repo, path))
    fig, axes = plt.subplots(3, 1, figsize=(7, 5.5), sharex=True)
    for mode, rows in curves.items():
        t = [float(r["t"]) for r in rows]
        axes[0].plot(t, [float(r["z_d"]) for r in rows], label=mode)
        axes[1].plot(t, [float(r["v_d"]) for r in rows], label=mode)
        axes[2].plot(t, [float(r["u_d"]) for r in rows], label=mode)
    axes[0].set_ylabel("depth [m]")
    axes[0].invert_yaxis()
    axes[1].set_ylabel("velocity [m/s]")
    axes[2].set_ylabel("thrust [N]")
    axes[2].set_xlabel("time [s]")
    axes[0].legend(loc="lower right", fontsize=8)
    axes[0].set_title("8 m descent, seamor.yaml: time-optimal vs energy-saving plan", fontsize=10)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return save_figure(ctx, fig, "paper_trajectories.png")


# uuv_launch prefixes each line of a service's output with "[name   ] ".
LAUNCH_PREFIX = re.compile(r"^\[[A-Za-z0-9_ -]+\] ")
LEG_LINE = re.compile(r"^\s*(\d+)\s+([-\d.]+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+ \.\. \S+|-)\s+(\S+)\s*$")


def parse_leg_table(text):
    """The mission planner's per-leg table (stack::format_leg_table) from uuv_launch's output."""
    legs = []
    header = False
    total = None
    for line in text.splitlines():
        line = LAUNCH_PREFIX.sub("", line)
        if "max |depth err| [mm]" in line:
            header = True
            legs = []
            continue
        if not header:
            continue
        m = LEG_LINE.match(line)
        if m:
            num = lambda s: None if s == "-" else float(s)  # noqa: E731
            legs.append({"leg": int(m.group(1)), "target_m": float(m.group(2)), "mode": m.group(3),
                         "planned_s": num(m.group(4)), "actual_s": num(m.group(5)),
                         "max_depth_err_mm": num(m.group(6)), "thrust_range_n": m.group(7),
                         "energy_j": num(m.group(8))})
        elif line.strip().startswith("total energy"):
            total = float(line.split()[2])
    return legs, total


def measure_demo(ctx):
    launch = "configs/launch/sim.yaml"
    rec_dir = os.path.join(ctx.repo, "recordings")
    before = set(glob.glob(os.path.join(rec_dir, "*.mcap")))
    cmd = [ctx.exe("uuv_launch"), launch]
    if ctx.args.demo_domain is not None:
        cmd += ["--domain", str(ctx.args.demo_domain)]
    t0 = time.time()
    out = ctx.run(cmd, 400)
    wall = time.time() - t0
    legs, total = parse_leg_table(out)
    if not legs:
        raise MeasurementError("uuv_launch printed no per-leg table (the mission did not complete?)")
    new = sorted(set(glob.glob(os.path.join(rec_dir, "*.mcap"))) - before - {os.path.join(rec_dir, "latest.mcap")},
                 key=os.path.getmtime)
    if not new:
        raise MeasurementError("the launch left no new recording in recordings/")
    mcap = os.path.relpath(new[-1], ctx.repo)
    speed = next((line.split("speed:", 1)[1].strip() for line in out.splitlines()
                  if LAUNCH_PREFIX.sub("", line).startswith("speed:")), None)
    plots = ctx.raw_file("demo_plots")
    ctx.run([ctx.exe("uuv_plot"), mcap, "-o", plots, "--dpi", "70"], 180)
    figures = []
    leg1 = sorted(glob.glob(os.path.join(ctx.repo, plots, "leg_1_*.png")))
    if leg1:
        shutil.copyfile(leg1[0], os.path.join(ctx.figures, "demo_leg_1.png"))
        figures.append("docs/figures/demo_leg_1.png")
    figures.insert(0, figure_demo(ctx, mcap))
    return {"legs": legs, "total_energy_j": total, "wall_s": round(wall, 1), "speed": speed,
            "recording": os.path.basename(mcap), "figures": figures}


def need_matplotlib():
    """The figures need matplotlib: e.g. a pyenv python first on PATH falls back to Debian's."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        debian = "/usr/bin/python3"
        if os.path.exists(debian) and os.path.realpath(sys.executable) != os.path.realpath(debian):
            os.execv(debian, [debian] + sys.argv)
        sys.stderr.write("results: matplotlib is missing (apt-get install python3-matplotlib)\n")
        sys.exit(1)


def pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save_figure(ctx, fig, name):
    os.makedirs(ctx.figures, exist_ok=True)
    fig.savefig(os.path.join(ctx.figures, name), dpi=72)
    pyplot().close(fig)
    return f"docs/figures/{name}"


def figure_demo(ctx, mcap):
    """The whole demo mission: designed vs actual depth, tracking error, thrust."""
    spec = importlib.util.spec_from_file_location("uuv_plot", os.path.join(ctx.repo, "tools/plot/uuv_plot.py"))
    uuv_plot = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(uuv_plot)
    bag = os.path.join(ctx.repo, ctx.exe("uuv_bag"))
    with tempfile.TemporaryDirectory(prefix="uuv-results-") as tmp:
        sp = uuv_plot.export(bag, os.path.join(ctx.repo, mcap), "uuv/depth_setpoint", tmp)
        st = uuv_plot.export(bag, os.path.join(ctx.repo, mcap), "uuv/vehicle_state", tmp)
        cmd = uuv_plot.export(bag, os.path.join(ctx.repo, mcap), "uuv/thrust_command", tmp)
    if not sp or not st:
        raise MeasurementError(f"{mcap}: no uuv/depth_setpoint or uuv/vehicle_state to plot")
    vid = st[0]["vehicle_id"]
    zd = {}
    for r in sp:
        if r["vehicle_id"] == vid and int(r["goal_id"]) != 0:
            zd[int(r["stamp_ns"])] = float(r["depth_m"])
    states = sorted(((int(r["stamp_ns"]), float(r["depth_m"])) for r in st if r["vehicle_id"] == vid))
    t0 = states[0][0]
    plt = pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(8, 5.5), sharex=True)
    ts = sorted(zd)
    axes[0].plot([(t - t0) / 1e9 for t in ts], [zd[t] for t in ts], label="designed", lw=1.0)
    axes[0].plot([(t - t0) / 1e9 for t, _ in states], [z for _, z in states], "--", label="actual", lw=1.0)
    axes[0].set_ylabel("depth [m]")
    axes[0].invert_yaxis()
    axes[0].legend(loc="upper right", fontsize=8)
    err = [((t - t0) / 1e9, 1e3 * (z - zd[t])) for t, z in states if t in zd]
    axes[1].plot([e[0] for e in err], [e[1] for e in err], lw=0.8)
    axes[1].set_ylabel("z - z_d [mm]")
    cmds = sorted((int(r["state_stamp_ns"]), float(r["heave_force_n"])) for r in cmd
                  if r["vehicle_id"] == vid and int(r["state_seq"]) != 0)
    axes[2].plot([(t - t0) / 1e9 for t, _ in cmds], [u for _, u in cmds], lw=0.8)
    axes[2].set_ylabel("thrust [N]")
    axes[2].set_xlabel("stack time [s]")
    axes[0].set_title("demo mission (configs/launch/sim.yaml, configs/missions/demo.yaml)", fontsize=10)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return save_figure(ctx, fig, "demo_mission.png")


def measure_core(ctx):
    out = ctx.run([ctx.exe("bench_core"), "--benchmark_color=false"], 600)
    rows = []
    ratio = None
    in_table = False
    for line in out.splitlines():
        if line.startswith("benchmark") and "median [ns]" in line:
            in_table = True
            continue
        if in_table:
            parts = line.split()
            if len(parts) == 3 and parts[0].startswith("BM_"):
                rows.append({"benchmark": parts[0], "median_ns": float(parts[1]), "p99_ns": float(parts[2])})
            elif not line.strip():
                in_table = False
        m = re.search(r"baseline / closed-form plan \(median\): ([\d.]+)x", line)
        if m:
            ratio = float(m.group(1))
    if not rows:
        raise MeasurementError("bench_core printed no median/p99 table")
    targets = next((line.split(":", 1)[1].strip() for line in out.splitlines() if line.startswith("targets:")), "")
    return {"rows": rows, "baseline_ratio": ratio, "targets": targets}


def measure_ident(ctx):
    path = ctx.raw_file("bench_ident.json")
    ctx.run([ctx.exe("bench_ident"), "--benchmark_color=false", f"--benchmark_out={path}",
             "--benchmark_out_format=json"], 900)
    doc = ctx.load_json(path)
    rows = {}
    for b in doc.get("benchmarks", []):
        if b.get("run_type") != "aggregate" or b.get("aggregate_name") not in ("median", "p99"):
            continue
        r = rows.setdefault(b["run_name"], {"benchmark": b["run_name"], "unit": b.get("time_unit", "")})
        r[b["aggregate_name"]] = b.get("real_time")
        if "uuv_ident_cpu_ms" in b:
            r[b["aggregate_name"] + "_cpu_ms"] = b["uuv_ident_cpu_ms"]
    if not rows:
        raise MeasurementError(f"{path}: no median/p99 aggregates")
    return {"rows": list(rows.values()), "fit": identify_figure(ctx)}


def vehicle_model(ctx, path):
    """a, b, N of a vehicle file's model: section (flat keys: no YAML parser needed)."""
    model = {}
    in_model = False
    with open(os.path.join(ctx.repo, path)) as f:
        for line in f:
            if re.match(r"^model:", line):
                in_model = True
                continue
            if in_model:
                m = re.match(r"^\s+(a|b|N):\s*([-\d.eE+]+)", line)
                if m:
                    model[m.group(1)] = float(m.group(2))
                elif line.strip() and not line.startswith((" ", "\t", "#")):
                    break
    return model


def identify_figure(ctx):
    """The identification the benchmark times, once more with its figure: the Seamor's
    120 s identify dive (bench_ident_writer) identified from the BlueROV2's file as the guess."""
    rec = ctx.raw_file("ident_rec.mcap")
    plots = ctx.raw_file("ident_plot")
    truth = "configs/vehicles/seamor.yaml"
    ctx.run([ctx.exe("bench_ident_writer"), rec, "--vehicle", truth, "--mission", "configs/missions/identify.yaml",
             "--duration", "120"], 300)
    out = ctx.run([ctx.exe("uuv_ident"), rec, "--vehicle-id", "auv1", "--vehicle", "configs/vehicles/bluerov2.yaml",
                   "-o", ctx.raw_file("ident_out.yaml"), "--json", "--plot", plots], 300)
    try:
        doc, _ = json.JSONDecoder().raw_decode(out[out.index("{"):])
    except ValueError as e:
        raise MeasurementError(f"uuv_ident --json: no JSON object in its output ({e})")
    fit_csv = os.path.join(plots, "ident_fit.csv")
    ctx.run([sys.executable, "tools/ident/uuv_ident_plot.py", fit_csv, "-o", "docs/figures/ident_fit.png", "--dpi", "60",
             "--title", "Seamor identified from its 120 s identify dive (guess: bluerov2.yaml)"], 120)
    return {"truth": vehicle_model(ctx, truth), "identified": {k: doc.get(k) for k in ("a", "b", "N")},
            "ci": {k: doc.get(k + "_ci") for k in ("a", "b", "N")}, "fit_rmse_m": doc.get("fit_rmse_m"),
            "samples": doc.get("samples"), "figures": ["docs/figures/ident_fit.png"]}


def measure_lockstep(ctx):
    path = ctx.raw_file("lockstep_bench.json")
    ctx.run(["python3", "bench/lockstep_bench.py", "--bin", ctx.bin, "--runs", str(ctx.args.lockstep_runs),
             "--json", path], 1500)
    runs = ctx.load_json(path)
    out = {"runs": len(runs), "by_load": {}}
    keys = ("speed_x", "floor_speed_x", "mean_step_us", "p50_us", "p99_us", "rtt_p50_us", "rtt_p99_us",
            "cpu_us_per_step_total", "failsafe_commands", "plan_wait_total_ms", "loadavg_1min")
    for load in ("quiet", "loaded"):
        rs = [r for r in runs if r["load"] == (load == "loaded")]
        if not rs:
            continue
        med = {k: render.median([float(r.get(k, 0.0)) for r in rs]) for k in keys}
        med["ratio_to_floor"] = med["speed_x"] / med["floor_speed_x"] if med["floor_speed_x"] else None
        med["speeds"] = [round(r["speed_x"], 1) for r in rs]
        med["n"] = len(rs)
        out["by_load"][load] = med
    return out


def measure_loop(ctx):
    path = ctx.raw_file("loop_bench.json")
    ctx.run(["python3", "bench/loop_bench.py", "--bin", ctx.bin, "--repo", ".", "--json", path], 900)
    doc = ctx.load_json(path)
    out = {"rates": {}, "scheduling": doc.get("scheduling", {})}
    for rate in ("100", "1000"):
        r = doc.get(rate)
        if not r:
            continue
        bare = r["bare"]["latency_us"]
        sim = r["stack"].get("plant_simulator", {})
        lat = sim.get("latency_us", {})
        services = {}
        misses = 0
        for name, rep in r["stack"].items():
            if not isinstance(rep, dict) or "cpu_s" not in rep:
                services[name] = {"error": rep.get("error", "no report") if isinstance(rep, dict) else "no report"}
                continue
            dur = float(rep.get("duration_s") or 1.0)
            services[name] = {"cpu_pct": 100.0 * float(rep["cpu_s"]) / dur, "rss_mb": float(rep["rss_bytes"]) / 1e6}
            misses += int(rep.get("deadline_missed_offered", 0)) + int(rep.get("deadline_missed_requested", 0))
        timer = r["timer"]
        out["rates"][rate] = {
            "bare_p50_us": bare.get("p50"), "bare_p99_us": bare.get("p99"), "bare_max_us": bare.get("max"),
            "stack_p50_us": lat.get("p50"), "stack_p99_us": lat.get("p99"), "stack_max_us": lat.get("max"),
            "p99_ratio": (lat["p99"] / bare["p99"]) if lat.get("p99") and bare.get("p99") else None,
            "deadline_misses": misses, "timer_ticks_late": timer.get("ticks_late"), "timer_ticks": timer.get("ticks"),
            "timer_late_p99_us": timer.get("late_us", {}).get("p99"), "services": services}
    return out


def measure_record(ctx):
    path = ctx.raw_file("record_bench.json")
    ctx.run(["python3", "bench/record_bench.py", "--bin", ctx.bin, "--repo", ".", "--json", path], 900)
    doc = ctx.load_json(path)
    runs = []
    for r in doc.get("runs", []):
        lat = r.get("latency_us", {})
        runs.append({"kind": r.get("kind"), "p50_us": lat.get("p50"), "p99_us": lat.get("p99"), "max_us": lat.get("max")})
    s = doc.get("summary", {})
    return {"runs": runs, "p99_median_off_us": s.get("p99_median_off_us"), "p99_median_on_us": s.get("p99_median_on_us"),
            "p99_ratio_on_off": s.get("p99_ratio_on_off"), "recorder_messages_per_s": s.get("recorder_messages_per_s"),
            "recorder_mb_per_s": s.get("recorder_mb_per_s"), "complete": doc.get("complete"),
            "duration_s": doc.get("duration_s")}


def measure_generator_cpu(ctx):
    path = ctx.raw_file("generator_cpu.json")
    cmd = ["python3", "bench/generator_cpu.py", "--bin", ctx.bin, "--runs", str(ctx.args.generator_runs), "--json", path]
    if ctx.args.generator_before:
        cmd += ["--bin-before", ctx.args.generator_before]
    ctx.run(cmd, 1500)
    doc = ctx.load_json(path)
    return {"builds": {k: v for k, v in doc.items() if isinstance(v, dict)},
            "generator_ratio_after_before": doc.get("generator_ratio_after_before"),
            "runs": ctx.args.generator_runs, "before": ctx.args.generator_before_label or ctx.args.generator_before}


def measure_faults(ctx):
    path = ctx.raw_file("faults.json")
    ctx.run(["python3", "bench/faults.py", "--bin", ctx.bin, "--repo", ".", "--trials", str(ctx.args.fault_trials),
             "--seed", "1", "--json", path], 6 * 3600)
    doc = ctx.load_json(path)
    spec = importlib.util.spec_from_file_location("faults", os.path.join(ctx.repo, "bench/faults.py"))
    faults = importlib.util.module_from_spec(spec)
    sys.path.insert(0, os.path.join(ctx.repo, "tests", "e2e"))
    spec.loader.exec_module(faults)
    trials = doc.get("trials", [])
    procs = [p for p in faults.ALL_PROCS if any(t.get("proc") == p for t in trials)]
    table = faults.table(trials, procs, ["kill", "stop"])
    bad = [t for t in trials if "t_fault_ns" not in t or t.get("why_not")]
    return {"seed": doc.get("seed"), "trials": len(trials), "not_as_promised": len(bad), "table_md": table}


def measure_secure(ctx):
    path = ctx.raw_file("secure_bench.json")
    ctx.run(["python3", "bench/secure_bench.py", "--bin", ctx.bin, "--repo", ".", "--launches",
             str(ctx.args.secure_launches), "--open-launches", str(ctx.args.secure_open_launches), "--json", path],
            6 * 3600)
    doc = ctx.load_json(path)
    return {k: v for k, v in doc.items() if k not in ("runs", "standby_runs")}


def measure_soak(ctx):
    path = ctx.raw_file("soak.json")
    ctx.run(["python3", "bench/soak.py", "--bin", ctx.bin, "--duration", str(ctx.args.soak_seconds), "--json", path],
            ctx.args.soak_seconds + 1800)
    doc = ctx.load_json(path)
    return {"duration_s": ctx.args.soak_seconds, "latency_windows": doc.get("latency_windows", []),
            "command_gaps_ms": doc.get("command_gaps_ms", {}), "legs": doc.get("legs", {}),
            "recording": {k: v for k, v in doc.get("recording", {}).items() if not isinstance(v, (list, dict))}}


MEASURE = {
    "paper": measure_paper, "demo": measure_demo, "core": measure_core, "ident": measure_ident,
    "lockstep": measure_lockstep, "loop": measure_loop, "record": measure_record,
    "generator-cpu": measure_generator_cpu, "faults": measure_faults, "secure": measure_secure,
    "soak": measure_soak,
}


def run_sections(args):
    repo = os.path.abspath(args.repo)
    names = [n for n in render.SECTIONS if render.SECTIONS[n]["default"]] if not args.only else \
        [n.strip() for n in args.only.split(",") if n.strip()]
    unknown = [n for n in names if n not in MEASURE]
    if unknown:
        sys.stderr.write(f"results: unknown section(s) {', '.join(unknown)} in --only; known: "
                         f"{', '.join(render.SECTIONS)}\n")
        return 2
    data_path = os.path.join(repo, args.data)
    doc = render.load_data(data_path) if os.path.exists(data_path) else {"sections": {}}
    commit, dirty = git_state(repo)
    failed = []
    t_all = time.time()
    for name in names:
        print(f"\n=== results: {name} ===", flush=True)
        ctx = Context(args)
        stamp = machine_stamp(repo, commit, dirty)
        t0 = time.time()
        try:
            data = MEASURE[name](ctx)
        except Exception as e:  # noqa: BLE001 - one broken section must not lose the others
            if not isinstance(e, MeasurementError):
                traceback.print_exc()
                e = f"{type(e).__name__}: {e} (the scripts' outputs are kept in {ctx.raw})"
            print(f"results: {name}: NOT MEASURED: {e}", flush=True)
            failed.append((name, str(e)))
            prev = doc["sections"].get(name, {})
            prev["failed"] = {"date": stamp["date"], "commit": commit, "reason": str(e), "commands": ctx.commands}
            doc["sections"][name] = prev
            render.save_data(data_path, doc)
            continue
        stamp["seconds"] = round(time.time() - t0, 1)
        stamp["commands"] = ctx.commands
        doc["sections"][name] = {"stamp": stamp, "data": data}
        render.save_data(data_path, doc)
        print(f"results: {name} done in {stamp['seconds']:.0f} s", flush=True)
    print(f"\nresults: {len(names) - len(failed)} of {len(names)} sections measured in "
          f"{(time.time() - t_all) / 60:.1f} min", flush=True)
    for name, why in failed:
        print(f"results: {name} left out: {why}")
    rc = render_all(args)
    return 1 if failed else rc


def render_all(args):
    repo = os.path.abspath(args.repo)
    try:
        doc = render.load_data(os.path.join(repo, args.data))
    except render.RenderError as e:
        sys.stderr.write(f"results: {e}\n")
        return 1
    out_path = os.path.join(repo, args.out)
    try:
        page, missing = render.page(doc)
    except render.RenderError as e:
        sys.stderr.write(f"results: {e}\n")
        return 1
    with open(out_path, "w") as f:
        f.write(page)
    print(f"results: wrote {os.path.relpath(out_path, repo)}")
    for name in missing:
        print(f"results: section {name!r} has no data: not measured yet (make results ONLY={name})")
    files = args.fill if args.fill is not None else \
        [os.path.join(repo, "README.md")] + sorted(glob.glob(os.path.join(repo, "docs", "*.md")))
    rc = 0
    for path in files:
        if os.path.abspath(path) == os.path.abspath(out_path) or not os.path.exists(path):
            continue
        try:
            changed = render.fill_file(path, doc, out_path)
        except render.RenderError as e:
            sys.stderr.write(f"results: {e}\n")
            rc = 1
            continue
        if changed:
            print(f"results: filled the marker blocks of {os.path.relpath(path, repo)}")
    return rc


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--run", action="store_true", help="measure the selected sections, then render")
    mode.add_argument("--render", action="store_true", help="render docs/results.md and the marker blocks only")
    mode.add_argument("--list", action="store_true", help="list the sections (* = in the default run)")
    ap.add_argument("--only", help="comma-separated sections to measure (default: the default set)")
    ap.add_argument("--repo", default=os.path.join(HERE, "..", ".."))
    ap.add_argument("--bin", default="build-bench/bin", help="a Release build's bin directory (make bench's)")
    ap.add_argument("--raw", default="build-bench/results", help="the scripts' own JSON and CSV outputs")
    ap.add_argument("--data", default="docs/results.json")
    ap.add_argument("--out", default="docs/results.md")
    ap.add_argument("--fill", nargs="*", help="files whose marker blocks to fill (default README.md docs/*.md)")
    ap.add_argument("--netns", help="run every measurement in this network namespace (ip netns exec)")
    ap.add_argument("--demo-domain", type=int, help="override the demo launch file's domain_id")
    ap.add_argument("--lockstep-runs", type=int, default=5)
    ap.add_argument("--generator-runs", type=int, default=3)
    ap.add_argument("--generator-before", help="bin directory of a build to compare the generator's CPU with")
    ap.add_argument("--generator-before-label", help="what that build is (e.g. its commit), shown on the page")
    ap.add_argument("--fault-trials", type=int, default=1)
    ap.add_argument("--secure-launches", type=int, default=20)
    ap.add_argument("--secure-open-launches", type=int, default=5)
    ap.add_argument("--soak-seconds", type=int, default=3600)
    args = ap.parse_args()
    if args.list:
        for name, s in render.SECTIONS.items():
            print(f"{'*' if s['default'] else ' '} {name:14s} {s['title']}")
        return 0
    if args.run:
        need_matplotlib()
        return run_sections(args)
    return render_all(args)


if __name__ == "__main__":
    sys.exit(main())
