#!/usr/bin/env python3
"""Bounded load test of `auvplan serve` (docs/api.md), loopback only, python3 stdlib.

Starts its own server on 127.0.0.1 (an ephemeral port, a fresh SQLite file in a temporary
directory), creates one G2-size mission (100 waypoints, 4886 edges) per client, then each of
the --clients threads sends a fixed share of --requests plan/event requests for its own
mission: position reports along the current plan, an edge closed now and then, a battery
estimate, and explicit re-plan requests. Reports throughput, latency percentiles and the
error count, stops the server with SIGTERM, and exits 1 if any request failed.

--slow-clients N adds N slow-loris connections for the whole run: each sends a request
head one byte every 0.5 s and opens a new connection when the server cuts it (the server's
--request-timeout), so the others' latencies show whether slow clients stall them.

  python3 bench/load_test.py --cli build/release/auvplan [--requests 400] [--clients 8]
                             [--slow-clients 8]
"""

import argparse
import http.client
import json
import os
import random
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time


def g2_mission(seed):
    rng = random.Random(seed)
    n = 100
    wps = [{"id": i + 1, "x": rng.uniform(0, 10000), "y": rng.uniform(0, 10000), "z": rng.uniform(0, 100)}
           for i in range(n)]
    pairs = [(i, j) for i in range(1, n + 1) for j in range(i + 1, n + 1)]
    keep = set(range(len(pairs)))
    # Drop edges at random (never the i-(i+1) chain, which keeps the graph connected).
    removable = [k for k, (i, j) in enumerate(pairs) if j != i + 1]
    for k in rng.sample(removable, len(pairs) - 4886):
        keep.discard(k)
    edges = []
    for k in sorted(keep):
        i, j = pairs[k]
        edges.append({"from": i, "to": j, "task": {"id": f"t{k}", "priority": rng.randint(1, 10),
                                                    "risk": round(rng.uniform(1, 5), 2),
                                                    "duration": rng.randint(60, 300)}})
    return {"format": "auvplan-mission/1", "name": f"load-{seed}", "vehicle": {"speed": 3.0},
            "time_available": 25200, "start": 1, "destination": n, "waypoints": wps, "edges": edges}


class Client:
    def __init__(self, port):
        self.conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)

    def request(self, method, path, body=None):
        data = None if body is None else json.dumps(body)
        headers = {"Content-Type": "application/json"} if data is not None else {}
        self.conn.request(method, path, body=data, headers=headers)
        res = self.conn.getresponse()
        text = res.read()
        return res.status, (json.loads(text) if text else None)


def worker(port, mission_id, count, plan_limit, seed, latencies, errors, lock):
    rng = random.Random(seed)
    c = Client(port)
    elapsed = 0.0
    route = None
    visited = [1]
    for k in range(count):
        kind = "plan" if route is None or k % 4 == 0 else "event"
        body = None
        if kind == "plan":
            path, body = f"/missions/{mission_id}/plan", {"time_limit": plan_limit}
        else:
            path = f"/missions/{mission_id}/events"
            here = visited[-1]
            rest = route[route.index(here) + 1:] if here in route else []
            roll = rng.random()
            elapsed += 600.0
            if rest and roll < 0.6:
                body = {"type": "position", "elapsed": elapsed, "at": rest[0]}
            elif len(rest) >= 2 and roll < 0.8:
                body = {"type": "edge_closed", "elapsed": elapsed, "edge": [rest[0], rest[1]]}
            else:
                body = {"type": "time", "elapsed": elapsed, "time_remaining": max(0.0, 25200 - elapsed) * 0.95}
        t0 = time.perf_counter()
        try:
            status, doc = c.request("POST", path, body)
        except (OSError, http.client.HTTPException) as e:
            status, doc = 0, {"error": str(e)}
            c = Client(port)
        dt = time.perf_counter() - t0
        ok = status in (200, 201)
        with lock:
            latencies.append((kind, dt))
            if not ok:
                errors.append((path, status, doc))
        if ok and doc and "plan" in doc:
            route = doc["plan"]["route"]
        if ok and body and body.get("type") == "position":
            visited.append(body["at"])


def slow_client(port, stop, cuts):
    """Trickles a request head that never ends; reconnects when the server cuts it."""
    head = b"GET /health HTTP/1.1\r\nHost: x\r\nX-Slow: " + b"z" * 100000
    while not stop.is_set():
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=5) as s:
                for k in range(len(head)):
                    if stop.wait(0.5):
                        return
                    s.sendall(head[k:k + 1])
        except OSError:
            cuts.append(1)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", default=os.environ.get("AUVPLAN_CLI", "build/release/auvplan"))
    ap.add_argument("--requests", type=int, default=400)
    ap.add_argument("--clients", type=int, default=8)
    ap.add_argument("--plan-time-limit", type=float, default=0.05, help="seconds per plan request")
    ap.add_argument("--planner", default="auto")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--slow-clients", type=int, default=0, help="slow-loris connections during the run")
    args = ap.parse_args()

    tmp = tempfile.mkdtemp(prefix="auvplan-load-")
    db = os.path.join(tmp, "load.db")
    server = subprocess.Popen([args.cli, "serve", "--db", db, "--host", "127.0.0.1", "--port", "0",
                               "--plan-time-limit", str(args.plan_time_limit), "--planner", args.planner],
                              stdout=subprocess.PIPE, text=True)
    try:
        line = server.stdout.readline()
        port = int(line.rsplit(":", 1)[1].split()[0])
        setup = Client(port)
        ids = []
        for k in range(args.clients):
            status, doc = setup.request("POST", "/missions", g2_mission(args.seed + k))
            if status != 201:
                raise SystemExit(f"creating a mission failed: {status} {doc}")
            ids.append(doc["id"])
        latencies, errors, lock = [], [], threading.Lock()
        shares = [args.requests // args.clients + (1 if k < args.requests % args.clients else 0)
                  for k in range(args.clients)]
        threads = [threading.Thread(target=worker, args=(port, ids[k], shares[k], args.plan_time_limit,
                                                         args.seed * 1000 + k, latencies, errors, lock))
                   for k in range(args.clients)]
        stop_slow, cuts = threading.Event(), []
        slow = [threading.Thread(target=slow_client, args=(port, stop_slow, cuts), daemon=True)
                for _ in range(args.slow_clients)]
        for t in slow:
            t.start()
        time.sleep(1.0 if slow else 0.0)  # let them occupy what they can first
        t0 = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        wall = time.perf_counter() - t0
        stop_slow.set()
    finally:
        server.send_signal(signal.SIGTERM)
        try:
            server.wait(timeout=30)
        except subprocess.TimeoutExpired:
            server.kill()

    def pct(values, p):
        values = sorted(values)
        if not values:
            return 0.0
        pos = p * (len(values) - 1)
        lo = int(pos)
        hi = min(lo + 1, len(values) - 1)
        return values[lo] + (values[hi] - values[lo]) * (pos - lo)

    print(f"auvplan serve load test: {len(latencies)} requests, {args.clients} clients, "
          f"planner {args.planner}, plan time limit {args.plan_time_limit} s, G2-size missions"
          + (f", {args.slow_clients} slow clients (cut {len(cuts)} times)" if args.slow_clients else ""))
    print(f"{'requests':<10} {'count':>6} {'p50 ms':>8} {'p99 ms':>8} {'max ms':>8}")
    for kind in ("plan", "event", "all"):
        v = [dt * 1e3 for k, dt in latencies if kind == "all" or k == kind]
        print(f"{kind:<10} {len(v):>6} {pct(v, 0.5):>8.1f} {pct(v, 0.99):>8.1f} {max(v, default=0):>8.1f}")
    print(f"throughput {len(latencies) / wall:.1f} requests/s over {wall:.2f} s; errors: {len(errors)}; "
          f"server exit code {server.returncode}")
    for e in errors[:5]:
        print("  error:", e, file=sys.stderr)
    subprocess.run(["rm", "-rf", tmp], check=False)
    return 1 if errors or server.returncode != 0 else 0


if __name__ == "__main__":
    sys.exit(main())
