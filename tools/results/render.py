"""Rendering of the results page and of the marker blocks (stdlib only: no measurement here).

docs/results.json: {"sections": {NAME: {"stamp": {...}, "data": {...}, "failed": {...}?}}}.
"""
import json
import os
import re


class RenderError(Exception):
    """Bad data or a bad marker; the message names the file (and line)."""


# Section order on the page; default = in `make results` without ONLY.
SECTIONS = {
    "paper": {"title": "Seed reproduction: uuv_design paper", "default": True},
    "demo": {"title": "Demo mission: uuv_launch configs/launch/sim.yaml", "default": True},
    "loop": {"title": "Real-time loop: state to command latency against the bare DDS round trip", "default": True},
    "lockstep": {"title": "Lockstep speed against the bare DDS round-trip floor", "default": True},
    "record": {"title": "Recorder beside the 100 Hz stack", "default": True},
    "generator-cpu": {"title": "Trajectory generator CPU at 100 Hz", "default": True},
    "core": {"title": "Closed-form plan: computation and evaluation time", "default": True},
    "ident": {"title": "Identification time (uuv_ident)", "default": True},
    "faults": {"title": "Fault matrix", "default": False},
    "secure": {"title": "Secured against open stack", "default": False},
    "soak": {"title": "Soak at 100 Hz", "default": False},
}
STAMP_FIELDS = ("commit", "dirty", "date", "nproc", "cpu", "kernel", "loadavg_1min", "commands")


def median(values):
    v = sorted(values)
    if not v:
        return None
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def load_data(path):
    try:
        with open(path) as f:
            doc = json.load(f)
    except OSError as e:
        raise RenderError(f"{path}: {e.strerror}")
    except ValueError as e:
        raise RenderError(f"{path}: not JSON ({e})")
    if not isinstance(doc, dict) or not isinstance(doc.get("sections"), dict):
        raise RenderError(f"{path}: no \"sections\" object")
    for name, sec in doc["sections"].items():
        if name not in SECTIONS:
            raise RenderError(f"{path}: unknown section {name!r} (known: {', '.join(SECTIONS)})")
        if "stamp" in sec:
            absent = [k for k in STAMP_FIELDS if k not in sec["stamp"]]
            if absent:
                raise RenderError(f"{path}: section {name!r}: stamp without {', '.join(absent)}")
    return doc


def save_data(path, doc):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(doc, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(tmp, path)


def fmt(v, spec=".1f", unit=""):
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, float)):
        return f"{v:{spec}}{unit}"
    return str(v)


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |" for r in rows]
    return "\n".join(out)


# --- per-section tables --------------------------------------------------------------------

def paper_rows(d):
    return [r for r in d.get("rows", []) if r.get("seed") is not None and r.get("rel_diff") is not None]


def t_paper(d):
    rows = []
    for r in d.get("rows", []):
        rel = r.get("rel_diff")
        rows.append([r["section"], r["item"], r["unit"], fmt(r.get("seed"), ".4g"), fmt(r.get("paper"), ".4f"),
                     fmt(None if rel is None else 100 * rel, "+.1f", " %"), fmt(r.get("smooth"), ".4f")])
    compared = paper_rows(d)
    worst = max(compared, key=lambda r: abs(r["rel_diff"]), default=None)
    text = table(["seed section", "item", "unit", "seed", "continuity: paper", "rel. diff", "continuity: smooth"], rows)
    if worst:
        text += (f"\n\n{len(compared)} figures compared with the seed's tables; the largest relative difference "
                 f"is {100 * abs(worst['rel_diff']):.1f} % ({worst['section']}, {worst['item']}). "
                 f"Simulations with a {fmt(1e3 * d['dt'], 'g')} ms RK4 / control step.")
    return text


def t_demo(d):
    rows = [[l["leg"], fmt(l["target_m"], ".2f"), l["mode"], fmt(l["planned_s"], ".2f"), fmt(l["actual_s"], ".2f"),
             fmt(l["max_depth_err_mm"], ".1f"), l["thrust_range_n"], fmt(l["energy_j"], ".1f")] for l in d["legs"]]
    text = table(["leg", "target [m]", "mode", "planned [s]", "actual [s]", "max abs depth err [mm]",
                  "thrust range [N]", "energy [J]"], rows)
    text += f"\n\nTotal energy {fmt(d.get('total_energy_j'), '.1f')} J; the launch took {fmt(d.get('wall_s'), '.0f')} s"
    if d.get("speed"):
        text += f" (planner: {d['speed']})"
    return text + "."


def t_loop(d):
    rows = []
    for rate, r in d["rates"].items():
        rows.append([f"{rate} Hz", fmt(r["bare_p50_us"]), fmt(r["bare_p99_us"]), fmt(r["stack_p50_us"]),
                     fmt(r["stack_p99_us"]), fmt(r["stack_max_us"]), fmt(r["p99_ratio"], ".2f"), r["deadline_misses"],
                     f"{fmt(r['timer_ticks_late'], 'd')} of {fmt(r['timer_ticks'], 'd')}"])
    text = table(["rate", "bare DDS p50 [us]", "bare DDS p99 [us]", "stack p50 [us]", "stack p99 [us]", "stack max [us]",
                  "p99 ratio stack / bare", "deadline misses", "bare timer ticks late"], rows)
    services = sorted({n for r in d["rates"].values() for n in r["services"]})
    srows = []
    for n in services:
        row = [n]
        for r in d["rates"].values():
            s = r["services"].get(n, {})
            row += [fmt(s.get("cpu_pct"), ".2f"), fmt(s.get("rss_mb"), ".1f")] if "cpu_pct" in s else \
                [s.get("error", "–"), "–"]
        srows.append(row)
    header = ["service"]
    for rate in d["rates"]:
        header += [f"CPU % of a core at {rate} Hz", f"RSS [MB] at {rate} Hz"]
    sched = "SCHED_FIFO" if any(d.get("scheduling", {}).values()) else "normal scheduling (SCHED_OTHER)"
    return text + "\n\n" + table(header, srows) + f"\n\nLatency at the simulator (state written -> its command taken); {sched}."


def loads(d):
    """The lockstep runs quiet first, then loaded."""
    return [(k, d["by_load"][k]) for k in ("quiet", "loaded") if k in d["by_load"]]


def t_lockstep(d):
    rows = []
    for load, r in loads(d):
        rows.append(["quiet" if load == "quiet" else "both cores saturated", r["n"], fmt(r["speed_x"], ".1f", "×"),
                     fmt(r["floor_speed_x"], ".1f", "×"), fmt(r["ratio_to_floor"], ".2f"), fmt(r["mean_step_us"], ".0f"),
                     fmt(r["p50_us"], ".0f"), fmt(r["p99_us"], ".0f"), fmt(r["cpu_us_per_step_total"], ".0f"),
                     fmt(r["failsafe_commands"], ".0f"), ", ".join(fmt(s, ".1f") for s in r["speeds"])])
    return table(["load", "runs", "speed (median)", "bare round-trip floor", "speed / floor", "mean step [us]",
                  "step p50 [us]", "step p99 [us]", "CPU per step, all services [us]", "failsafe commands",
                  "speed per run"], rows) + "\n\nThe demo mission in lockstep at 100 Hz; the floor is one loopback " \
        "round trip per step with the lockstep QoS and no work (uuv_dds_pingpong --lockstep), run beside it."


def t_record(d):
    rows = [[i + 1, r["kind"], fmt(r["p50_us"]), fmt(r["p99_us"]), fmt(r["max_us"])] for i, r in enumerate(d["runs"])]
    text = table(["run", "recorder", "p50 [us]", "p99 [us]", "max [us]"], rows)
    return text + (f"\n\np99 state→command with the recorder {fmt(d['p99_median_on_us'])} us, without "
                   f"{fmt(d['p99_median_off_us'])} us (median of runs): ratio {fmt(d['p99_ratio_on_off'], '.2f')}. "
                   f"Recorder {fmt(d['recorder_messages_per_s'], '.0f')} messages/s, "
                   f"{fmt(d['recorder_mb_per_s'], '.3f')} MB/s; recording complete: {fmt(d['complete'])}.")


def t_generator_cpu(d):
    builds = d["builds"]
    services = sorted({n for b in builds.values() for n in b})
    rows = [[n] + [fmt(100 * builds[b].get(n, 0.0), ".2f") for b in builds] for n in services]
    text = table(["service"] + [f"CPU % of a core ({b})" for b in builds], rows)
    text += f"\n\nThe demo mission in real time at 100 Hz, median of {d['runs']} runs."
    if d.get("generator_ratio_after_before") is not None:
        text += f" Generator after / before: {d['generator_ratio_after_before']:.2f} (before: {d['before']})."
    else:
        text += " No second build was given to compare with (make results ONLY=generator-cpu GENERATOR_BEFORE=DIR/bin)."
    return text


def t_core(d):
    rows = [[r["benchmark"], fmt(r["median_ns"]), fmt(r["p99_ns"])] for r in d["rows"]]
    text = table(["benchmark", "median [ns]", "p99 [ns]"], rows)
    if d.get("baseline_ratio"):
        text += f"\n\nNumerical baseline / closed-form plan (median): {d['baseline_ratio']:.0f}×."
    if d.get("targets"):
        text += f" Targets: {d['targets']}."
    return text


def interval(v):
    if isinstance(v, (list, tuple)) and len(v) == 2:
        return f"{fmt(v[0], '.4g')} .. {fmt(v[1], '.4g')}"
    return fmt(v, ".4g")


def t_ident(d):
    rows = [[r["benchmark"].split("/")[0], r["unit"], fmt(r.get("median"), ".2f"), fmt(r.get("p99"), ".2f"),
             fmt(r.get("median_cpu_ms"), ".1f")] for r in d["rows"]]
    text = table(["benchmark", "unit", "median", "p99", "uuv_ident CPU median [ms]"], rows) + \
        "\n\nEstimation on a 120 s / 100 Hz recording (target < 1 s)."
    fit = d.get("fit")
    if fit:
        frows = [[k, fmt(fit["truth"].get(k), ".3g"), fmt(fit["identified"].get(k), ".4g"), interval(fit["ci"].get(k))]
                 for k in ("a", "b", "N")]
        text += ("\n\nThe same identification once more, with its figure (the recording's true model from "
                 "configs/vehicles/seamor.yaml):\n\n"
                 + table(["parameter", "true", "identified", "confidence interval"], frows)
                 + f"\n\nFit RMSE {fmt(1e3 * fit['fit_rmse_m'] if fit.get('fit_rmse_m') is not None else None, '.2f')} mm"
                 f" over {fmt(fit.get('samples'), '.0f')} samples.")
    return text


def t_faults(d):
    return d["table_md"] + f"\n\n{d['trials']} trials (seed {d['seed']}); not as promised: {d['not_as_promised']}."


def t_secure(d):
    rows = []
    for mode in ("secured", "open"):
        s = d.get(mode, {})
        lat = s.get("latency_us", {})
        first = s.get("first_command_s", {})
        rows.append([mode, s.get("launches"), s.get("completed"), fmt(first.get("p50"), ".2f"), fmt(first.get("max"), ".2f"),
                     fmt(lat.get("p50")), fmt(lat.get("p99")), s.get("neutral_events")])
    text = table(["stack", "launches", "completed", "first command p50 [s]", "first command max [s]",
                  "state→command p50 [us]", "state→command p99 [us]", "neutral events"], rows)
    return text + f"\n\np99 ratio secured / open {fmt(d.get('p99_ratio'), '.2f')}, p50 ratio {fmt(d.get('p50_ratio'), '.2f')}."


def t_soak(d):
    rows = [[f"{fmt(w['from_min'], '.0f')} min", w["n"], fmt(w["p50_us"], ".0f"), fmt(w["p99_us"], ".0f"),
             fmt(w["max_us"], ".0f")] for w in d["latency_windows"]]
    text = table(["window from", "commands", "p50 [us]", "p99 [us]", "max [us]"], rows)
    order = lambda k: float(k[1:]) if k.startswith(">") else float("inf")  # noqa: E731 - "max" last
    gaps = ", ".join(f"{k} ms: {fmt(v, '.1f' if k == 'max' else 'g')}"
                     for k, v in sorted(d.get("command_gaps_ms", {}).items(), key=lambda kv: order(kv[0])))
    legs = d.get("legs", {})
    return text + (f"\n\n{d['duration_s'] / 60:g} min at 100 Hz. Command gaps at the recorder: {gaps}. "
                   f"Legs done {legs.get('done')} of {legs.get('started')} started; worst leg max depth error "
                   f"{fmt(legs.get('max_depth_err_m_max'), '.3f')} m.")


TABLES = {"paper": t_paper, "demo": t_demo, "loop": t_loop, "lockstep": t_lockstep, "record": t_record,
          "generator-cpu": t_generator_cpu, "core": t_core, "ident": t_ident, "faults": t_faults,
          "secure": t_secure, "soak": t_soak}
assert set(TABLES) == set(SECTIONS)


# --- headline ------------------------------------------------------------------------------

def headline_rows(sections):
    """[(section, what, result)] of the measured sections; the unmeasured ones say so."""
    rows = []

    def data(name):
        return sections.get(name, {}).get("data")

    d = data("paper")
    if d:
        c = paper_rows(d)
        tables = [abs(r["rel_diff"]) for r in c if r["section"].startswith("Table")]
        sim_rows = [r for r in c if not r["section"].startswith("Table")]
        # A tracking error is not a figure to reproduce but one to beat: reported as the ratio
        # of ours to the seed's, the plan's times and forces as the relative difference.
        errors = [r for r in sim_rows if "err" in r["item"]]
        sims = [abs(r["rel_diff"]) for r in sim_rows if "err" not in r["item"]]
        if tables:
            rows.append(("paper", "Seed's Tables 6.6-6.7 (plan milestones), continuity: paper",
                         f"{len(tables)} figures, largest relative difference {100 * max(tables):.1f} %"))
        if sims:
            rows.append(("paper", "Seed's Simulations 1-4 and Fig. 6.4: times, velocities, forces",
                         f"{len(sims)} figures, relative difference median {100 * median(sims):.1f} %, "
                         f"largest {100 * max(sims):.1f} %"))
        if errors:
            ratios = [1.0 + r["rel_diff"] for r in errors]
            worst = max(errors, key=lambda r: r["rel_diff"])
            rows.append(("paper", "Seed's Simulations 1-4 and Fig. 6.4: tracking errors, ours / the seed's",
                         f"{len(errors)} errors, ratio median {median(ratios):.2f}, largest "
                         f"{1.0 + worst['rel_diff']:.2f} ({worst['section']}, {worst['item']})"))
    d = data("demo")
    if d:
        errs = [l["max_depth_err_mm"] for l in d["legs"] if l["max_depth_err_mm"] is not None]
        rows.append(("demo", "Demo mission, per-leg max abs depth error",
                     f"{len(d['legs'])} legs: {', '.join(fmt(e, '.1f') for e in errs)} mm"))
    d = data("loop")
    if d:
        for rate, r in d["rates"].items():
            rows.append(("loop", f"State→command latency p99 at {rate} Hz, ratio to the bare DDS round trip",
                         f"{fmt(r['stack_p99_us'], '.0f')} us / {fmt(r['bare_p99_us'], '.0f')} us = "
                         f"{fmt(r['p99_ratio'], '.2f')}"))
    d = data("lockstep")
    if d:
        for load, r in loads(d):
            rows.append(("lockstep", f"Lockstep speed, {'quiet' if load == 'quiet' else 'both cores saturated'}",
                         f"{fmt(r['speed_x'], '.1f', '×')} (floor {fmt(r['floor_speed_x'], '.1f', '×')}: "
                         f"{fmt(r['ratio_to_floor'], '.2f')} of it)"))
    d = data("record")
    if d:
        rows.append(("record", "Recorder on: state→command p99 ratio to off", fmt(d["p99_ratio_on_off"], ".2f")))
    d = data("generator-cpu")
    if d:
        after = d["builds"].get("after", {}).get("trajectory_generator")
        before = d["builds"].get("before", {}).get("trajectory_generator")
        text = fmt(None if after is None else 100 * after, ".2f", " % of a core")
        if before is not None and d.get("generator_ratio_after_before") is not None:
            text += f" (before: {100 * before:.2f} %, ratio {d['generator_ratio_after_before']:.2f})"
        rows.append(("generator-cpu", "Trajectory generator CPU at 100 Hz", text))
    d = data("core")
    if d:
        plan = next((r for r in d["rows"] if r["benchmark"] == "BM_Plan"), None)
        if plan:
            rows.append(("core", "Closed-form plan, median", f"{fmt(plan['median_ns'], '.0f')} ns "
                         f"({fmt(d.get('baseline_ratio'), '.0f', '×')} faster than the numerical baseline)"))
    d = data("ident")
    if d:
        est = next((r for r in d["rows"] if r["benchmark"].startswith("BM_IdentCli")), None) or d["rows"][0]
        rows.append(("ident", f"Identification of a 120 s recording, the whole uuv_ident command",
                     f"median {fmt(est.get('median'), '.0f')} {est['unit']}, p99 {fmt(est.get('p99'), '.0f')} {est['unit']}"))
    d = data("faults")
    if d:
        rows.append(("faults", "Fault matrix: trials as promised", f"{d['trials'] - d['not_as_promised']} of {d['trials']}"))
    d = data("secure")
    if d:
        rows.append(("secure", "Secured / open state→command p99", fmt(d.get("p99_ratio"), ".2f")))
    d = data("soak")
    if d:
        worst = max((w["p99_us"] for w in d["latency_windows"] if w.get("p99_us") is not None), default=None)
        rows.append(("soak", f"Soak {d['duration_s'] / 60:.0f} min: worst window p99", fmt(worst, ".0f", " us")))
    return rows


def t_headline(sections, link):
    rows = [[f"[{what}]({link}#{name})", result, fmt(sections[name]["stamp"]["loadavg_1min"], ".1f")]
            for name, what, result in headline_rows(sections)]
    measured = {name for name, _, _ in headline_rows(sections)}
    missing = [n for n in SECTIONS if SECTIONS[n]["default"] and n not in measured]
    text = table(["measurement", "result", "load average at its start"], rows)
    if missing:
        text += f"\n\nNot measured yet: {', '.join(missing)}."
    return text


# --- the page ------------------------------------------------------------------------------

def stamp_text(name, sec):
    s = sec["stamp"]
    lines = [f"- commit `{s['commit']}`{' (tree dirty)' if s['dirty'] else ' (clean tree)'}, {s['date']}; "
             f"{s['nproc']} CPUs ({s['cpu']}), kernel {s['kernel']}, load average (1 min) at the start "
             f"{fmt(s['loadavg_1min'], '.2f')}" + (f"; took {s['seconds']:.0f} s" if "seconds" in s else ""),
             "- command (`make results ONLY=" + name + "` runs it):", "", "```sh"]
    lines += s["commands"] + ["```"]
    return "\n".join(lines)


def section_text(name, sec):
    d = sec.get("data")
    try:
        body = TABLES[name](d)
    except (KeyError, TypeError, ValueError, ZeroDivisionError) as e:
        raise RenderError(f"section {name!r}: data unusable for its table ({type(e).__name__}: {e})")
    parts = [stamp_text(name, sec), "", body]
    figures = d.get("figures", []) + (d.get("fit") or {}).get("figures", [])
    for fig in figures:
        parts += ["", f"![{os.path.basename(fig)}](figures/{os.path.basename(fig)})"]
    if figures:
        parts += ["", "Figures: " + ", ".join(f"`{f}`" for f in figures) + " (written by the commands above, or "
                  "drawn by tools/results/results.py from their outputs)."]
    return "\n".join(parts)


def page(doc):
    """(markdown of docs/results.md, [names of sections without data])."""
    sections = doc["sections"]
    out = ["# Results", "",
           "Generated by `make results` (tools/results/results.py) from docs/results.json; do not edit by hand.",
           "`make results ONLY=name,...` re-measures some sections and keeps the others; "
           "`make results-render` re-renders this page and the marker blocks of README.md and docs/*.md.", "",
           "## Headline", "", t_headline(sections, ""), "", "## Sections", ""]
    for name, s in SECTIONS.items():
        state = "measured" if sections.get(name, {}).get("data") else "not measured yet"
        out.append(f"- [{s['title']}](#{name}){'' if s['default'] else ' (not in the default run)'}: {state}")
    missing = []
    for name, s in SECTIONS.items():
        sec = sections.get(name, {})
        out += ["", f'<a id="{name}"></a>', "", f"## {s['title']}", ""]
        if sec.get("data"):
            out.append(section_text(name, sec))
        else:
            missing.append(name)
            out.append(f"Not measured yet: `make results ONLY={name}`"
                       + ("" if s["default"] else " (not in the default run: slow).") + "")
        if sec.get("failed"):
            f = sec["failed"]
            out += ["", f"The last attempt ({f['date']}, commit `{f['commit']}`) did not measure it: {f['reason']}"
                    + (" The figures above are from the run stamped above." if sec.get("data") else "")]
    return "\n".join(out) + "\n", missing


# --- marker blocks -------------------------------------------------------------------------

OPEN = re.compile(r"<!--\s*results:([A-Za-z0-9_-]+)\s*-->")
CLOSE = re.compile(r"<!--\s*/results:([A-Za-z0-9_-]+)\s*-->")


def named_table(name, doc, link):
    if name == "headline":
        return t_headline(doc["sections"], link)
    if name not in SECTIONS:
        return None
    sec = doc["sections"].get(name, {})
    if not sec.get("data"):
        return f"Not measured yet: `make results ONLY={name}`."
    return TABLES[name](sec["data"]) + f"\n\n([{SECTIONS[name]['title']}]({link}#{name}))"


def fill_text(text, doc, link, where):
    """text with every marker block's content replaced by its table; where names the file."""
    lines = text.split("\n")
    out = []
    i = 0
    while i < len(lines):
        line = lines[i]
        close = CLOSE.search(line)
        if close:
            raise RenderError(f"{where}:{i + 1}: <!-- /results:{close.group(1)} --> without its opening marker")
        m = OPEN.search(line)
        if not m:
            out.append(line)
            i += 1
            continue
        name = m.group(1)
        content = named_table(name, doc, link)
        if content is None:
            raise RenderError(f"{where}:{i + 1}: <!-- results:{name} --> names no table "
                              f"(headline or one of {', '.join(SECTIONS)})")
        j = i + 1
        while j < len(lines):
            if OPEN.search(lines[j]):
                raise RenderError(f"{where}:{i + 1}: <!-- results:{name} --> is not closed before the marker at "
                                  f"line {j + 1}")
            c = CLOSE.search(lines[j])
            if c:
                if c.group(1) != name:
                    raise RenderError(f"{where}:{j + 1}: <!-- /results:{c.group(1)} --> closes "
                                      f"<!-- results:{name} --> of line {i + 1}")
                break
            j += 1
        if j == len(lines):
            raise RenderError(f"{where}:{i + 1}: <!-- results:{name} --> is not closed "
                              f"(no <!-- /results:{name} -->)")
        out += [line, content, lines[j]]
        i = j + 1
    return "\n".join(out)


def fill_file(path, doc, results_md):
    """Fills path's marker blocks in place; True when it changed."""
    with open(path) as f:
        text = f.read()
    link = os.path.relpath(results_md, os.path.dirname(os.path.abspath(path)))
    new = fill_text(text, doc, link, path)
    if new == text:
        return False
    with open(path, "w") as f:
        f.write(new)
    return True
