#!/usr/bin/env python3
"""Runs one test command in a network namespace of its own (loopback up), then removes it.

  python3 netns_run.py [--name NAME] -- COMMAND [ARGS...]

The DDS / e2e cases run through this wrapper (tests/CMakeLists.txt, UUV_TEST_NETNS) so that
several can run at once: a case's participants see only its own loopback, never another
case's traffic nor another engineer's, whatever their domain ids. Exit code: the command's
(a signal ending it gives 128 + the signal number). When the command has ended (or this
wrapper is stopped: ctest's timeout sends SIGTERM / SIGKILL to it), every process still in
the namespace is stopped (SIGTERM, then SIGKILL after 3 s) and the namespace is deleted.

Needs root and `ip netns` (iproute2): CMake probes that at configure time and, without it,
runs the same cases without this wrapper, one at a time (RESOURCE_LOCK). Run by hand without
those rights, it says so and exits 2.
"""
import os
import signal
import subprocess
import sys
import time


def ip(*args, check=True):
    r = subprocess.run(["ip"] + list(args), capture_output=True, text=True)
    if check and r.returncode != 0:
        raise RuntimeError(f"ip {' '.join(args)}: exit {r.returncode}: {r.stderr.strip()}")
    return r


def pids_in(ns):
    r = ip("netns", "pids", ns, check=False)
    return [int(p) for p in r.stdout.split() if p.isdigit() and int(p) != os.getpid()]


def signal_all(pids, sig):
    for pid in pids:
        try:
            os.kill(pid, sig)
        except ProcessLookupError:
            pass


def clean_up(ns):
    """Stops whatever the command left in the namespace, then deletes it."""
    left = pids_in(ns)
    if left:
        print(f"netns_run: stopping {len(left)} process(es) left in {ns}: {left}", flush=True)
        signal_all(left, signal.SIGTERM)
        end = time.monotonic() + 3.0
        while time.monotonic() < end and pids_in(ns):
            time.sleep(0.1)
        signal_all(pids_in(ns), signal.SIGKILL)
        end = time.monotonic() + 3.0
        while time.monotonic() < end and pids_in(ns):
            time.sleep(0.05)
    ip("netns", "del", ns, check=False)


def main(argv):
    name = "t"
    if len(argv) >= 2 and argv[0] == "--name":
        name = argv[1]
        argv = argv[2:]
    if not argv or argv[0] != "--" or len(argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    cmd = argv[1:]
    # /run/netns/<ns>: unique per wrapper process; short, as interface-free names should be.
    ns = f"uuvt-{name[:24]}-{os.getpid()}"
    try:
        ip("netns", "add", ns)
    except (RuntimeError, FileNotFoundError) as e:
        print(f"netns_run: cannot create a network namespace ({e}); needs root and iproute2 "
              f"(configure with -DUUV_TEST_NETNS=OFF to run the cases without one, serially)",
              file=sys.stderr)
        return 2
    child = None

    def stop(signum, _frame):
        if child is not None and child.poll() is None:
            child.send_signal(signum)
        clean_up(ns)
        sys.exit(128 + signum)

    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, stop)
    try:
        ip("netns", "exec", ns, "ip", "link", "set", "lo", "up")
        print(f"netns_run: {ns} (loopback only)", flush=True)
        child = subprocess.Popen(["ip", "netns", "exec", ns] + cmd)
        rc = child.wait()
        return 128 - rc if rc < 0 else rc
    finally:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        clean_up(ns)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
