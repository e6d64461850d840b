#!/usr/bin/env python3
"""uuv_bag record --report is valid JSON whatever the file name holds (quote, backslash,
non-ASCII, a tab), with every key tests/ and bench/ read.

  python3 bag_report_json.py BIN_DIR DOMAIN

A short recording with no publisher on its own domain (ctest bag_report_json, domain 170).
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

KEYS = ("service", "file", "compression", "messages", "bytes_written", "payload_bytes",
        "duration_s", "log_span_s", "messages_per_s", "mb_per_s", "messages_dropped",
        "samples_lost", "serialize_failures", "log_time_clamped", "reception_lag_ms", "topics",
        "samples_lost_per_topic", "cpu_s", "rss_bytes")


def main():
    bin_dir, domain = sys.argv[1], sys.argv[2]
    tmp = tempfile.mkdtemp(prefix="uuv-bag-report-")
    ok = False
    try:
        name = os.path.join(tmp, 'a "quoted" back\\slash \u00fc\tname.mcap')
        report = os.path.join(tmp, "report.json")
        cmd = [os.path.join(bin_dir, "uuv_bag"), "record", "-o", name, "--duration", "1",
               "--report", report, "--domain", domain, "--vehicle-id", "report-1"]
        p = subprocess.run(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, timeout=60)
        if p.returncode != 0:
            print(f"FAILED: uuv_bag record exit {p.returncode}\n{p.stdout}")
            return 1
        with open(report, encoding="utf-8") as f:
            text = f.read()
        try:
            r = json.loads(text)
        except ValueError as e:
            print(f"FAILED: the report is not JSON ({e}):\n{text}")
            return 1
        missing = [k for k in KEYS if k not in r]
        checks = [
            (r.get("file") == name, f"file name round-trips: {r.get('file')!r} == {name!r}"),
            (not missing, f"every key present (missing: {missing})"),
            (r.get("service") == "bag_record", "service is bag_record"),
            (set(r.get("reception_lag_ms", {})) == {"mean", "max"}, "reception_lag_ms has mean and max"),
            (len(r.get("topics", {})) == 7, f"seven topics counted ({sorted(r.get('topics', {}))})"),
            (os.path.exists(name), "the recording exists under that name"),
        ]
        ok = True
        for good, msg in checks:
            print(("  ok: " if good else "  FAILED: ") + msg)
            ok &= good
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("PASSED" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
