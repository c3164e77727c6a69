#!/usr/bin/env python3
"""Event throughput of `auvplan serve` against the length of a mission's history.

Starts its own server on 127.0.0.1 (ephemeral port, fresh SQLite file), creates one G2-size
mission and posts events with "replan": false from one keep-alive client: position reports
along the mission's chain of waypoints, task changes and battery estimates, so that the
state grows with the history (visited, changed). Prints the requests/s of a
window of --window events at the start and after --events events, the server's CPU time per
event in each (from /proc), and the size of the state then. python3 stdlib only.

  python3 bench/event_throughput.py --cli build/release/auvplan [--events 6000] [--window 300]
"""

import argparse
import http.client
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from load_test import g2_mission  # noqa: E402


def event(k):
    elapsed = 0.5 * k
    at = 2 + k // 64  # along the 1-2-...-100 chain, one waypoint every 64 events (never twice)
    if k % 64 == 0 and at < 100:
        return {"type": "position", "elapsed": elapsed, "at": at, "replan": False}
    if k % 2 == 0:
        return {"type": "task_changed", "elapsed": elapsed, "task": {"edge": [1, 2]},
                "priority": 1 + k % 9, "replan": False}
    return {"type": "time", "elapsed": elapsed, "time_remaining": 20000, "replan": False}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", required=True)
    ap.add_argument("--events", type=int, default=6000, help="history before the second window")
    ap.add_argument("--window", type=int, default=300, help="events timed in each window")
    args = ap.parse_args()

    tmp = tempfile.mkdtemp(prefix="auvplan-events-")
    server = subprocess.Popen([args.cli, "serve", "--db", os.path.join(tmp, "e.db"), "--host", "127.0.0.1",
                               "--port", "0"], stdout=subprocess.PIPE, text=True)
    try:
        port = int(server.stdout.readline().rsplit(":", 1)[1].split()[0])
        conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)

        def request(method, path, body=None):
            conn.request(method, path, body=None if body is None else json.dumps(body),
                         headers={"Content-Type": "application/json"} if body is not None else {})
            res = conn.getresponse()
            text = res.read()
            if res.status not in (200, 201):
                raise SystemExit(f"{method} {path}: {res.status} {text[:300]!r}")
            return text

        mid = json.loads(request("POST", "/missions", g2_mission(1)))["id"]
        path = f"/missions/{mid}/events"

        def cpu_seconds():
            # The server's user + system time: less sensitive to a busy machine than the wall
            # clock (fsync waits and other processes' turns are not in it).
            with open(f"/proc/{server.pid}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
            return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")

        def window(first):
            reply_bytes = 0
            t0, c0 = time.perf_counter(), cpu_seconds()
            for k in range(first, first + args.window):
                reply_bytes += len(request("POST", path, event(k)))
            wall, cpu = time.perf_counter() - t0, cpu_seconds() - c0
            return args.window / wall, 1000 * cpu / args.window, reply_bytes / args.window

        start_rate, start_cpu, start_reply = window(0)
        for k in range(args.window, args.events):
            request("POST", path, event(k))
        late_rate, late_cpu, late_reply = window(args.events)
        state = json.loads(request("GET", f"/missions/{mid}"))["state"]
        print(f"{args.cli}: events/s {start_rate:.0f} at 0, {late_rate:.0f} after {args.events}; "
              f"server CPU ms/event {start_cpu:.2f} -> {late_cpu:.2f}; "
              f"reply bytes {start_reply:.0f} -> {late_reply:.0f}; "
              f"state {len(json.dumps(state)) / 1000:.0f} KB", flush=True)
    finally:
        server.send_signal(signal.SIGTERM)
        server.wait(timeout=30)


if __name__ == "__main__":
    main()
