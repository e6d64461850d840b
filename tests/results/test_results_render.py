#!/usr/bin/env python3
"""The results page's rendering, from a fixture (no measurement): the stamp of every section,
the marker blocks (filled, idempotent, an unclosed or unknown marker is an error naming
file:line), a section without data reported on the page and on the output, bad stamps refused.

  test_results_render.py [--repo DIR]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

failures = []


def check(cond, what):
    print(("ok     " if cond else "FAILED ") + what)
    if not cond:
        failures.append(what)


def render(tool, data, out, fill):
    p = subprocess.run([sys.executable, tool, "--render", "--data", data, "--out", out, "--fill"] + fill,
                       capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repo", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
    a = ap.parse_args()
    tool = os.path.join(a.repo, "tools", "results", "results.py")
    fixture = os.path.join(a.repo, "tests", "results", "fixture.json")
    with tempfile.TemporaryDirectory(prefix="uuv-results-test-") as tmp:
        docs = os.path.join(tmp, "docs")
        os.makedirs(docs)
        out = os.path.join(docs, "results.md")
        page_path = os.path.join(tmp, "README.md")
        page = ("# Title\n\nBefore.\n<!-- results:headline -->\nstale text\n<!-- /results:headline -->\n"
                "Between.\n<!-- results:lockstep -->\n<!-- /results:lockstep -->\nAfter.\n")
        with open(page_path, "w") as f:
            f.write(page)

        rc, so, se = render(tool, fixture, out, [page_path])
        check(rc == 0, f"render of the fixture exits 0 (rc {rc}: {se.strip()})")
        with open(out) as f:
            md = f.read()
        # the stamp of each measured section
        for text, what in (("commit `0123456789` (clean tree)", "commit and clean tree"),
                           ("commit `abcdefabcd` (tree dirty)", "a dirty tree said"),
                           ("2026-01-02 03:04 UTC", "date"), ("2 CPUs (Fixture CPU @ 1.00GHz)", "nproc and CPU model"),
                           ("kernel 6.1.0-fixture", "kernel"), ("load average (1 min) at the start 1.25", "load average"),
                           ("build-bench/bin/uuv_design paper --json", "the exact command"),
                           ('<a id="paper"></a>', "anchor paper"), ('<a id="lockstep"></a>', "anchor lockstep"),
                           ("| Table 6.6 | t1 | s | 2 | 2.0200 | +1.0 % | 2.0300 |", "a paper row"),
                           ("50.0×", "lockstep speed")):
            check(text in md, f"results.md: {what}")
        # a section without data is reported, not dropped
        check("Not measured yet: `make results ONLY=demo`" in md, "results.md: the missing demo section is reported")
        check("section 'demo' has no data" in so, "the output reports the missing demo section")
        check("Not measured yet: demo" in md, "the headline lists the missing default sections")

        with open(page_path) as f:
            filled = f.read()
        check("stale text" not in filled, "marker block: old content replaced")
        check("(docs/results.md#paper)" in filled, "marker block: headline row links to its section")
        check("(docs/results.md#lockstep)" in filled and "| quiet | 1 | 50.0× |" in filled,
              "marker block: a section table with its link")
        check(filled.startswith("# Title\n\nBefore.\n<!-- results:headline -->\n") and filled.endswith("After.\n"),
              "marker block: the text around the markers kept")
        rc, _, _ = render(tool, fixture, out, [page_path])
        with open(page_path) as f:
            again = f.read()
        check(rc == 0 and again == filled, "marker filling is idempotent")

        bad = os.path.join(tmp, "bad.md")
        with open(bad, "w") as f:
            f.write("# x\n\n<!-- results:headline -->\nno end\n")
        rc, _, se = render(tool, fixture, out, [bad])
        check(rc != 0 and f"{bad}:3:" in se and "not closed" in se, f"an unclosed marker fails naming file:line ({se.strip()})")
        with open(bad) as f:
            check(f.read() == "# x\n\n<!-- results:headline -->\nno end\n", "a file with a bad marker is left as it was")
        with open(bad, "w") as f:
            f.write("<!-- results:nosuch -->\n<!-- /results:nosuch -->\n")
        rc, _, se = render(tool, fixture, out, [bad])
        check(rc != 0 and f"{bad}:1:" in se and "nosuch" in se, "a marker naming no table fails naming file:line")

        with open(fixture) as f:
            doc = json.load(f)
        del doc["sections"]["paper"]["stamp"]["kernel"]
        broken = os.path.join(tmp, "broken.json")
        with open(broken, "w") as f:
            json.dump(doc, f)
        rc, _, se = render(tool, broken, out, [])
        check(rc != 0 and "kernel" in se and "paper" in se, "a stamp without a field is refused, naming it")
    # the demo's per-leg table as uuv_launch prints it (each line prefixed with the service)
    sys.path.insert(0, os.path.join(a.repo, "tools", "results"))
    import results
    out = ("[mission_planner     ] leg   target [m]  mode            planned [s]  actual [s]  max |depth err| [mm]"
           "   thrust range [N]  energy [J]\n"
           "[mission_planner     ] 1           4.00  time-optimal           5.95        5.94                   2.3"
           "      -50.9 .. 66.9      1256.7\n"
           "[mission_planner     ] 2           8.00  energy-saving          9.94           -                     -"
           "                  -           -\n"
           "[mission_planner     ] total energy 1256.7 J\n")
    legs, total = results.parse_leg_table(out)
    check(len(legs) == 2 and legs[0]["max_depth_err_mm"] == 2.3 and legs[0]["thrust_range_n"] == "-50.9 .. 66.9"
          and legs[1]["actual_s"] is None and total == 1256.7, f"the launch's per-leg table parsed ({legs}, {total})")
    print(f"{len(failures)} failed" if failures else "all passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
