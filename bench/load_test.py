#!/usr/bin/env python3
"""Bounded load, soak and abuse test of `auvplan serve` (docs/api.md), loopback only, python3 stdlib.

Every phase starts its own server on 127.0.0.1 (an ephemeral port, a fresh SQLite file in a
temporary directory removed at the end) and stops it with SIGTERM. Phases (--phase, a comma
list, default `load`):

load    the original load test: one G2-size mission (100 waypoints, 4886 edges) per client;
        each of the --clients threads sends a fixed share of --requests plan/event requests
        for its own mission (position reports along the current plan, an edge closed now and
        then, a battery estimate, explicit re-plan requests). Fails on any error.

mixed   --clients (32) clients for --seconds (60) on --missions (8) G1-size missions made by
        `auvplan generate --preset G1`. Client k works on mission k mod M; the first client of
        each mission is its vehicle (70 % events, a third of them re-planning, 30 % reads), the
        others are operators (reads, and --plan-share (15 %) POST .../plan). Reads are GET of the mission,
        its current plan, its history, the mission list and /health. Each client pauses a
        random exponential --think (0) seconds between requests. The clients run in --procs
        processes, so that the client's own interpreter lock does not queue their replies.
        Reports p50/p95/p99/max per request class and per read path. Goals: 0 errors;
        p99 <= 100 ms for reads and for events without re-planning, and <= 100 ms plus the
        plan time limit for events that re-plan (200 ms and 200 ms plus the limit with
        --slow-clients); plan requests have no latency goal.

memory  --large-missions (50) missions of --large-waypoints (2000) waypoints, each created and
        planned in turn under --memory-budget (300 MB), the server's VmRSS sampled from /proc
        every 20 ms (and its VmHWM at the end). Fails if the peak exceeds the budget plus the
        allowance: 2 x one mission's matrices (the mission of the request being served is
        not in the budget, and planning it builds a residual copy) plus --rss-overhead
        (150 MB: the binary, the heap and SQLite). Planning uses --large-planner (repair).

kill    the mixed load (fewer clients: --kill-clients, 8) plus mission creations, and --kills
        (20) kill -9 of the server at random moments (seeded by --seed), each --kill-min to
        --kill-max seconds after the server came up. After each kill `PRAGMA
        integrity_check` (python sqlite3) must say ok; after each restart every acknowledged
        write (a mission, event or plan that got a 2xx) must be listed by the API
        (GET /missions, GET /missions/ID/history). Requests cut by a kill are not errors;
        any other failure is.

--quick runs mixed, memory and kill small enough (< 40 s on 2 cores) for a ctest, and checks
only errors, lost writes, integrity and memory (no latency goals). --slow-clients N adds N
slow-loris connections during load and mixed: each sends a request head one byte every
0.5 s and opens a new connection when the server cuts it (--request-timeout). Exit 1 when
a goal is missed.

  python3 bench/load_test.py --cli build/release/auvplan [--requests 400] [--clients 8]
  python3 bench/load_test.py --cli build/release/auvplan --phase mixed [--slow-clients 8]
  python3 bench/load_test.py --cli build/release/auvplan --phase memory,kill
  python3 bench/load_test.py --cli build/release/auvplan --quick
"""

import argparse
import http.client
import json
import math
import multiprocessing
import os
import random
import shutil
import signal
import socket
import sqlite3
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


def generated_mission(cli, *args):
    """A mission of `auvplan generate` (its JSON text)."""
    return subprocess.run([cli, "generate", *args], check=True, capture_output=True, text=True).stdout


class Client:
    def __init__(self, port):
        self.conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)

    def request(self, method, path, body=None):
        data = None if body is None else (body if isinstance(body, str) else json.dumps(body))
        headers = {"Content-Type": "application/json"} if data is not None else {}
        self.conn.request(method, path, body=data, headers=headers)
        res = self.conn.getresponse()
        text = res.read()
        return res.status, (json.loads(text) if text else None)


class Server:
    """`auvplan serve` on 127.0.0.1, an ephemeral port; the database outlives a kill."""

    def __init__(self, cli, db, extra):
        self.cli, self.db, self.extra = cli, db, extra
        self.proc, self.port = None, None

    def start(self):
        self.proc = subprocess.Popen([self.cli, "serve", "--db", self.db, "--host", "127.0.0.1",
                                      "--port", "0", *self.extra], stdout=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline()
        if "listening" not in line:
            self.proc.wait(timeout=30)
            raise SystemExit(f"serve did not start (exit {self.proc.returncode}): {line!r}")
        self.port = int(line.split("http://127.0.0.1:", 1)[1].split()[0])
        return self.port

    def rss(self, field="VmRSS"):
        """The server's resident memory in bytes (/proc), 0 once it is gone."""
        try:
            with open(f"/proc/{self.proc.pid}/status") as f:
                for line in f:
                    if line.startswith(field + ":"):
                        return int(line.split()[1]) * 1024
        except OSError:
            pass
        return 0

    def kill9(self):
        self.proc.send_signal(signal.SIGKILL)
        self.proc.wait()

    def stop(self):
        """SIGTERM; returns the exit code (the server is killed after 30 s)."""
        if self.proc is None or self.proc.poll() is not None:
            return None if self.proc is None else self.proc.returncode
        self.proc.send_signal(signal.SIGTERM)
        try:
            return self.proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            return "killed after 30 s"


def pct(values, p):
    values = sorted(values)
    if not values:
        return 0.0
    pos = p * (len(values) - 1)
    lo = int(pos)
    hi = min(lo + 1, len(values) - 1)
    return values[lo] + (values[hi] - values[lo]) * (pos - lo)


def print_table(samples, classes):
    """samples: (class, seconds); prints count and percentiles in ms per class."""
    print(f"{'requests':<16} {'count':>6} {'p50 ms':>8} {'p95 ms':>8} {'p99 ms':>8} {'max ms':>8}")
    for kind in classes:
        v = [dt * 1e3 for k, dt in samples if kind == "all" or k == kind]
        print(f"{kind:<16} {len(v):>6} {pct(v, 0.5):>8.1f} {pct(v, 0.95):>8.1f} {pct(v, 0.99):>8.1f} "
              f"{max(v, default=0):>8.1f}")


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


def start_slow_clients(port, n):
    stop, cuts = threading.Event(), []
    for _ in range(n):
        threading.Thread(target=slow_client, args=(port, stop, cuts), daemon=True).start()
    time.sleep(1.0 if n else 0.0)  # let them occupy what they can first
    return stop, cuts


# ---- phase load ---------------------------------------------------------------------------------

def load_worker(port, mission_id, count, plan_limit, seed, latencies, errors, lock):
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


def phase_load(args, tmp):
    server = Server(args.cli, os.path.join(tmp, "load.db"),
                    ["--plan-time-limit", str(args.plan_time_limit), "--planner", args.planner])
    port = server.start()
    try:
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
        threads = [threading.Thread(target=load_worker, args=(port, ids[k], shares[k], args.plan_time_limit,
                                                              args.seed * 1000 + k, latencies, errors, lock))
                   for k in range(args.clients)]
        stop_slow, cuts = start_slow_clients(port, args.slow_clients)
        t0 = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        wall = time.perf_counter() - t0
        stop_slow.set()
    finally:
        code = server.stop()
    print(f"auvplan serve load test: {len(latencies)} requests, {args.clients} clients, "
          f"planner {args.planner}, plan time limit {args.plan_time_limit} s, G2-size missions"
          + (f", {args.slow_clients} slow clients (cut {len(cuts)} times)" if args.slow_clients else ""))
    print_table(latencies, ("plan", "event", "all"))
    print(f"throughput {len(latencies) / wall:.1f} requests/s over {wall:.2f} s; errors: {len(errors)}; "
          f"server exit code {code}")
    for e in errors[:5]:
        print("  error:", e, file=sys.stderr)
    return not errors and code == 0


# ---- the mixed clients (phases mixed and kill) ---------------------------------------------------

class Target:
    """Where the clients send: the port changes at each restart, and requests wait while down."""

    def __init__(self, port):
        self.port, self.up, self.down_since, self.stopped = port, threading.Event(), None, False
        self.starts = 1  # a connection made before the last start may be to a killed server
        self.up.set()


class Tally:
    """One client's results: latencies per class and read path, failures, acknowledged writes."""

    def __init__(self):
        self.samples, self.paths, self.errors = [], [], []
        self.missions, self.events, self.plans = [], [], []  # acknowledged writes (ids)
        self.cut = 0  # requests cut by a kill (phase kill)


def mixed_client(target, mission_id, mission_ids, vehicle, seed, until, think, plan_limit, plan_share, tally,
                 create_text=None):
    """Requests until `until` (perf_counter); see the module docstring for the mix."""
    rng = random.Random(seed)
    conn, conn_start = None, None
    elapsed, route, visited = 0.0, None, [1]
    while time.perf_counter() < until and not target.stopped:
        if think > 0:
            time.sleep(min(rng.expovariate(1.0 / think), 5 * think))
        roll = rng.random()
        body, kind = None, "read"
        if create_text is not None and roll < 0.03:
            method, path, kind, body = "POST", "/missions", "create", create_text
        elif (vehicle and roll < 0.7) or (not vehicle and roll >= 1 - plan_share):
            if vehicle:
                method, path = "POST", f"/missions/{mission_id}/events"
                elapsed += 1.0
                here = visited[-1]
                rest = route[route.index(here) + 1:] if route and here in route else []
                replan = rng.random() < 1 / 3
                kind = "event+replan" if replan else "event"
                if rest and rng.random() < 0.3:
                    body = {"type": "position", "elapsed": elapsed, "at": rest[0]}
                else:
                    body = {"type": "time", "elapsed": elapsed,
                            "time_remaining": max(0.0, 25200 - elapsed) * rng.uniform(0.9, 1.0)}
                body["replan"] = replan
            else:
                method, path, kind = "POST", f"/missions/{rng.choice(mission_ids)}/plan", "plan"
                body = {"time_limit": plan_limit}
        else:
            method = "GET"
            m = mission_id if rng.random() < 0.7 else rng.choice(mission_ids)
            path = rng.choice([f"/missions/{m}", f"/missions/{m}/plan", f"/missions/{m}/history",
                               "/missions", "/health"])
        if not target.up.wait(timeout=max(0.0, until - time.perf_counter())):
            break
        t0 = time.perf_counter()
        try:
            if conn is None or conn_start != target.starts:
                conn, conn_start = Client(target.port), target.starts
            status, doc = conn.request(method, path, body)
        except (OSError, http.client.HTTPException, ValueError) as e:
            conn = None
            if target.down_since is not None or not target.up.is_set() or conn_start != target.starts:
                tally.cut += 1  # the server was killed under this request: not acknowledged
                continue
            status, doc = 0, {"error": repr(e)}
        dt = time.perf_counter() - t0
        tally.samples.append((kind, dt))
        if kind == "read":
            generic = "/" + "/".join("ID" if p.isdigit() else p for p in path.strip("/").split("/"))
            tally.paths.append((generic, dt))
        if status not in (200, 201):
            tally.errors.append((method, path, status, str(doc)[:300]))
            continue
        if kind == "create":
            tally.missions.append(doc["id"])
        elif kind in ("event", "event+replan"):
            tally.events.append((mission_id, doc["event_id"]))
            if body["type"] == "position":
                visited.append(body["at"])
        if method == "POST" and doc and "plan" in doc and "plan_id" in doc:
            tally.plans.append((int(path.split("/")[2]), doc["plan_id"]))
            if kind != "plan":
                route = doc["plan"]["route"]


def setup_missions(port, texts):
    """Creates and plans each mission once (so that reads of its plan succeed); returns the ids."""
    c = Client(port)
    ids = []
    for text in texts:
        status, doc = c.request("POST", "/missions", text)
        if status != 201:
            raise SystemExit(f"creating a mission failed: {status} {doc}")
        ids.append(doc["id"])
        status, doc = c.request("POST", f"/missions/{ids[-1]}/plan", {})
        if status != 200:
            raise SystemExit(f"planning mission {ids[-1]} failed: {status} {doc}")
    return ids


def client_process(port, jobs, out):
    """Runs the given clients as threads of this process; sends their tallies back."""
    target = Target(port)
    tallies = [Tally() for _ in jobs]
    threads = [threading.Thread(target=mixed_client, args=(target, *job, tally)) for job, tally in zip(jobs, tallies)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    out.send([(t.samples, t.paths, t.errors) for t in tallies])
    out.close()


def mixed_jobs(args, ids, until, clients):
    m = len(ids)
    return [(ids[k % m], ids, k < m, args.seed * 1000 + k, until, args.think, args.plan_time_limit, args.plan_share)
            for k in range(clients)]


# ---- phase mixed ----------------------------------------------------------------------------------

def phase_mixed(args, tmp):
    texts = [generated_mission(args.cli, "--preset", "G1", "--seed", str(args.seed + k))
             for k in range(args.missions)]
    server = Server(args.cli, os.path.join(tmp, "mixed.db"),
                    ["--plan-time-limit", str(args.plan_time_limit), "--planner", args.planner])
    port = server.start()
    samples, paths, errors = [], [], []
    try:
        ids = setup_missions(port, texts)
        stop_slow, cuts = start_slow_clients(port, args.slow_clients)
        until = time.perf_counter() + args.seconds
        jobs = mixed_jobs(args, ids, until, args.clients)
        procs = max(1, min(args.procs, args.clients))
        ctx = multiprocessing.get_context("fork")
        children = []
        for p in range(procs):
            recv, send = ctx.Pipe(duplex=False)
            child = ctx.Process(target=client_process, args=(port, jobs[p::procs], send))
            child.start()
            children.append((child, recv))
        t0 = time.perf_counter()
        for child, recv in children:
            for s, ps, es in recv.recv():
                samples += s
                paths += ps
                errors += es
            child.join()
        wall = time.perf_counter() - t0
        stop_slow.set()
        load = os.getloadavg()
    finally:
        code = server.stop()
    print(f"auvplan serve mixed load: {args.clients} clients on {args.missions} G1-size missions for "
          f"{args.seconds} s, think {args.think} s, planner {args.planner}, plan time limit "
          f"{args.plan_time_limit} s" + (f", {args.slow_clients} slow clients (cut {len(cuts)} times)"
                                         if args.slow_clients else ""))
    print_table(samples, ("read", "event", "event+replan", "plan", "all"))
    print_table(paths, sorted({p for p, _ in paths}))
    print(f"throughput {len(samples) / wall:.1f} requests/s over {wall:.2f} s; errors: {len(errors)}; "
          f"server exit code {code}; load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    for e in errors[:5]:
        print("  error:", e, file=sys.stderr)
    ok = not errors and code == 0
    if not args.quick:
        goal = 0.2 if args.slow_clients else 0.1
        for kind, limit in (("read", goal), ("event", goal), ("event+replan", goal + args.plan_time_limit)):
            p99 = pct([dt for k, dt in samples if k == kind], 0.99)
            if p99 > limit:
                print(f"goal missed: {kind} p99 {p99 * 1e3:.1f} ms > {limit * 1e3:.0f} ms")
                ok = False
    return ok


# ---- phase memory -----------------------------------------------------------------------------------

def phase_memory(args, tmp):
    n = args.large_waypoints
    texts = [generated_mission(args.cli, "-n", str(n), "-m", str(2 * n), "--seed", str(args.seed + k))
             for k in range(3)]
    budget = args.memory_budget * 1e6
    matrices = 28.0 * n * n  # kMatrixBytesPerPair per ordered pair (docs/api.md, Memory)
    limit = budget + 2 * matrices + args.rss_overhead * 1e6
    server = Server(args.cli, os.path.join(tmp, "memory.db"),
                    ["--memory-budget", str(args.memory_budget), "--planner", args.large_planner,
                     "--plan-time-limit", str(args.large_plan_time_limit)])
    port = server.start()
    peak, stop, errors = [0], threading.Event(), []

    def sample():
        while not stop.wait(0.02):
            peak[0] = max(peak[0], server.rss())

    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    t0 = time.perf_counter()
    try:
        c = Client(port)
        for k in range(args.large_missions):
            status, doc = c.request("POST", "/missions", texts[k % len(texts)])
            if status != 201:
                errors.append(("create", status, str(doc)[:300]))
                continue
            status, doc = c.request("POST", f"/missions/{doc['id']}/plan", {})
            if status != 200:
                errors.append(("plan", status, str(doc)[:300]))
        stop.set()
        sampler.join()
        hwm, final = server.rss("VmHWM"), server.rss()
    finally:
        stop.set()
        code = server.stop()
    wall = time.perf_counter() - t0
    top = max(peak[0], hwm)
    print(f"auvplan serve memory: {args.large_missions} missions of {n} waypoints ({matrices / 1e6:.0f} MB of "
          f"matrices each) created and planned in turn in {wall:.1f} s, --memory-budget {args.memory_budget} MB, "
          f"planner {args.large_planner}")
    print(f"resident: peak {top / 1e6:.0f} MB (sampled VmRSS {peak[0] / 1e6:.0f}, VmHWM {hwm / 1e6:.0f}), "
          f"at the end {final / 1e6:.0f} MB; limit {limit / 1e6:.0f} MB = budget + 2 x {matrices / 1e6:.0f} MB "
          f"+ {args.rss_overhead} MB; errors: {len(errors)}; server exit code {code}")
    for e in errors[:5]:
        print("  error:", e, file=sys.stderr)
    if top > limit:
        print(f"goal missed: peak resident {top / 1e6:.0f} MB > {limit / 1e6:.0f} MB")
    return not errors and code == 0 and top <= limit


# ---- phase kill -------------------------------------------------------------------------------------

def integrity(db):
    con = sqlite3.connect(db)
    try:
        return [r[0] for r in con.execute("PRAGMA integrity_check")]
    finally:
        con.close()


def lost_writes(port, tallies):
    """The acknowledged writes the API does not list after a restart."""
    c = Client(port)
    status, doc = c.request("GET", "/missions")
    listed = {m["id"] for m in doc["missions"]} if status == 200 else set()
    lost = [("mission", m) for t in tallies for m in t.missions if m not in listed]
    events, plans = {}, {}
    for t in tallies:
        for m, e in t.events:
            events.setdefault(m, set()).add(e)
        for m, p in t.plans:
            plans.setdefault(m, set()).add(p)
    for m in sorted(set(events) | set(plans)):
        have_e, have_p = set(), set()
        path = f"/missions/{m}/history?limit=10000"
        while path:  # the history comes in pages, each naming the next
            status, doc = c.request("GET", path)
            if status != 200:
                break
            have_e |= {e["id"] for e in doc["events"]}
            have_p |= {p["id"] for p in doc["plans"]}
            path = doc.get("next")
        lost += [("event", m, e) for e in events.get(m, set()) - have_e]
        lost += [("plan", m, p) for p in plans.get(m, set()) - have_p]
    return lost


def phase_kill(args, tmp):
    texts = [generated_mission(args.cli, "--preset", "G1", "--seed", str(args.seed + k))
             for k in range(args.missions)]
    db = os.path.join(tmp, "kill.db")
    server = Server(args.cli, db, ["--plan-time-limit", str(args.plan_time_limit), "--planner", args.planner])
    target = Target(server.start())
    rng = random.Random(args.seed)
    ids = setup_missions(target.port, texts)
    tallies = [Tally() for _ in range(args.kill_clients)]
    until = time.perf_counter() + 3600
    threads = [threading.Thread(target=mixed_client, args=(target, *job, tally),
                                kwargs={"create_text": texts[0]}, daemon=True)
               for job, tally in zip(mixed_jobs(args, ids, until, args.kill_clients), tallies)]
    for t in threads:
        t.start()
    failures, t0 = [], time.perf_counter()
    try:
        for k in range(args.kills):
            time.sleep(rng.uniform(args.kill_min, args.kill_max))
            target.up.clear()
            target.down_since = time.perf_counter()
            server.kill9()
            time.sleep(0.1)  # the clients see their connections cut
            check = integrity(db)
            if check != ["ok"]:
                failures.append((k, "integrity_check", check[:5]))
            target.port = server.start()
            target.starts += 1
            lost = lost_writes(target.port, tallies)
            if lost:
                failures.append((k, "lost", lost[:5], len(lost)))
            target.down_since = None
            target.up.set()
    finally:
        target.stopped = True
        target.up.set()
        for t in threads:
            t.join(timeout=30)
    wall = time.perf_counter() - t0
    errors = [e for t in tallies for e in t.errors]
    final_lost = lost_writes(target.port, tallies) if server.proc.poll() is None else ["server gone"]
    code = server.stop()
    acked = (sum(len(t.missions) for t in tallies), sum(len(t.events) for t in tallies),
             sum(len(t.plans) for t in tallies))
    print(f"auvplan serve kill -9: {args.kills} kills at seeded random moments ({args.kill_min}-{args.kill_max} s "
          f"apart, seed {args.seed}) under {args.kill_clients} clients on {args.missions} G1-size missions, "
          f"{wall:.1f} s")
    print(f"acknowledged: {acked[0]} missions created, {acked[1]} events, {acked[2]} plans; requests cut by a "
          f"kill: {sum(t.cut for t in tallies)}; lost after a restart: {sum(f[3] for f in failures if f[1] == 'lost')}; "
          f"integrity_check not ok: {sum(1 for f in failures if f[1] == 'integrity_check')}; errors: {len(errors)}")
    for f in failures[:5]:
        print("  failure:", f, file=sys.stderr)
    for e in errors[:5]:
        print("  error:", e, file=sys.stderr)
    return not failures and not errors and not final_lost and code == 0


PHASES = {"load": phase_load, "mixed": phase_mixed, "memory": phase_memory, "kill": phase_kill}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", default=os.environ.get("AUVPLAN_CLI", "build/release/auvplan"))
    ap.add_argument("--phase", default="load", help="comma list of: load, mixed, memory, kill")
    ap.add_argument("--quick", action="store_true", help="mixed, memory and kill, small (a ctest)")
    ap.add_argument("--requests", type=int, default=400, help="load: requests in all")
    ap.add_argument("--clients", type=int, default=None, help="load: 8, mixed: 32")
    ap.add_argument("--plan-time-limit", type=float, default=0.05, help="seconds per plan request")
    ap.add_argument("--planner", default="auto")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--slow-clients", type=int, default=0, help="slow-loris connections during load/mixed")
    ap.add_argument("--seconds", type=float, default=60.0, help="mixed: duration")
    ap.add_argument("--missions", type=int, default=8, help="mixed, kill: G1-size missions")
    ap.add_argument("--think", type=float, default=0.0, help="mixed, kill: mean pause between a client's requests")
    ap.add_argument("--plan-share", type=float, default=0.15, help="mixed, kill: an operator's share of plan requests")
    ap.add_argument("--procs", type=int, default=4, help="mixed: client processes")
    ap.add_argument("--large-missions", type=int, default=50)
    ap.add_argument("--large-waypoints", type=int, default=2000)
    ap.add_argument("--large-planner", default="repair")
    ap.add_argument("--large-plan-time-limit", type=float, default=0.1)
    ap.add_argument("--memory-budget", type=float, default=300.0, help="memory: MB, the serve flag")
    ap.add_argument("--rss-overhead", type=float, default=150.0, help="memory: MB allowed beyond the budget "
                    "and two missions' matrices")
    ap.add_argument("--kills", type=int, default=20)
    ap.add_argument("--kill-clients", type=int, default=8)
    ap.add_argument("--kill-min", type=float, default=0.5, help="kill: least seconds between a start and its kill")
    ap.add_argument("--kill-max", type=float, default=3.0)
    args = ap.parse_args()
    phases = args.phase.split(",")
    if args.quick:
        phases = ["mixed", "memory", "kill"]
        args.seconds, args.missions, args.procs = 6.0, 8, 2
        args.large_missions, args.large_waypoints, args.memory_budget = 10, 1000, 60.0
        args.kills, args.kill_min, args.kill_max = 5, 0.3, 1.2
    for p in phases:
        if p not in PHASES:
            ap.error(f"unknown phase {p!r}; expected one of {', '.join(PHASES)}")
    if args.clients is None:
        args.clients = 8 if phases == ["load"] else 32
    ok = True
    for p in phases:
        tmp = tempfile.mkdtemp(prefix=f"auvplan-{p}-")
        try:
            t0 = time.perf_counter()
            passed = PHASES[p](args, tmp)
            print(f"phase {p}: {'passed' if passed else 'FAILED'} ({time.perf_counter() - t0:.1f} s)\n", flush=True)
            ok = ok and passed
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
