#!/usr/bin/env python3
"""Whether two auvplan binaries give equal results: fixed seeds, fixed iteration counts.

Usage:
  bench/equal_results.py --binary build/release/auvplan --out new.txt
      [--compare bench/results/2026-12-25-equal-results-8d0d1ef.txt] [--jobs 2]
      [--data ../shared/data] [--only REGEX]

It runs `auvplan solve FILE --planner P --seed S --iterations N --threads 1 --out route.json
--quiet` on every case below, reads the route JSON (src/io/route_json.cpp: status, metrics.
weight, route, iterations, bound) and writes one JSON line per case after a `#` header (the
binary, its commit, the machine). With --compare it then diffs the run against an earlier
record, prints each differing case and exits 1 on any difference (a case missing on either
side counts; with --only, the earlier record's other cases are not asked for).

Cases (single-threaded; iteration and node limits, never a time limit alone, since the
machine is noisy and a result must not depend on it):
  generate  `auvplan generate --preset G1|G2 --seed k` (k = 1..10): the mission file's
            SHA-256, so that a difference in a G case can be told from one in the generator.
            These are the missions of `auvplan experiment table2 --vary-graph` (graph k has
            generator seed k, planner seed k).
  auto      the iterated local search, --iterations 5000, seeds 1 and 2, on the 49
            Tsiligirides instances (sets 1-3), the 51 OPLib instances with n <= 100 and the
            20 G missions (planner seed 1, 2 for the first ten; the mission's k and k + 1 for
            G). Compared in full: status, weight (to 1e-9), waypoint ids, iterations.
  exact     `--param warm_start=false --iterations 20000` (a node limit: the Guard and the
            own tree count every node against it), on the same 120 instances. Compared in
            full, bound included. Without warm_start=false the exact planner starts from an
            `auto` run of 0.02-0.5 s of wall time, whose route depends on the machine's load;
            the greedy start it falls back to is deterministic. CBC runs single-threaded and
            the root loop has no time test without a time limit, so the same binary gives the same nodes and route.
            An instance not proven within 20000 nodes keeps its deterministic best route,
            bound and status `feasible`.
  exact-warm  the exact planner as users run it (the `auto` warm start), --iterations 20000,
            on the Tsiligirides and G instances, which it proves in well under a second:
            only status and weight are compared, and the weight only when both records are
            `optimal` (then it is the proven optimum; the route may be another optimum and
            the node count follows the warm start).
  auto-merge  tour merging (`--param merge=1 --time-limit 5 --cpu-time`) on the 20 G
            missions: only status and weight, as for exact-warm. Tour merging cannot be made
            deterministic: TourMergingPlanner::merges() returns false whenever an iteration limit
            is set (so every `auto` case above is the plain local search, also with merge=1),
            and its stages (the starts' slices, the merges' share, the search after them) are
            cut by the clock. What is deterministic is a proven optimum: on G1 and G2 the
            first merge proves the mission's optimum within 0.3-2.6 s of CPU time (G2 seed
            10 is the slowest; with a 1 s limit it stays unproven), so status `optimal` and
            the weight are compared; a run that fails to prove it shows as a status
            difference (the machine's load, or a real regression: run it again).

The whole run for one binary takes about 6 minutes of CPU time (346 s for 449 solves at
8d0d1ef on a 2-core AMD EPYC; the slowest case, exact on OPLib pr76-gen4-70, takes about a
minute), more wall time on a loaded machine; each record's header gives its figures. --jobs 2
runs two cases at once (the results do not depend on it).
"""

import argparse
import concurrent.futures
import csv
import hashlib
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
import time

AUTO_ITERATIONS = 5000
AUTO_SEEDS = (1, 2)
EXACT_NODES = 20000
MERGE_SECONDS = 5.0
G_SEEDS = range(1, 11)
CASE_TIMEOUT = 600  # seconds of wall time a single solve may take before it counts as failed
WEIGHT_TOLERANCE = 1e-9


def tsiligirides(data):
    root = os.path.join(data, "tsiligirides")
    out = []
    for s in ("set1", "set2", "set3"):
        for f in sorted(os.listdir(os.path.join(root, s))):
            if f.endswith(".txt"):
                out.append((f"tsiligirides/{s}/{f}", os.path.join(root, s, f)))
    if len(out) != 49:
        sys.exit(f"expected the 49 Tsiligirides instances under {root}, found {len(out)}")
    return out


def oplib_small(data):
    root = os.path.join(data, "oplib")
    out = []
    with open(os.path.join(root, "reference.csv"), newline="") as f:
        for row in csv.DictReader(f):
            if int(row["n"]) <= 100:
                out.append((f"oplib/{row['instance']}", os.path.join(root, row["instance"])))
    out.sort()
    if len(out) != 51:
        sys.exit(f"expected 51 OPLib instances with n <= 100 in {root}/reference.csv, found {len(out)}")
    return out


def build_cases(data, missions):
    """[(key, planner label, instance label, path, seed, solve args, comparison)]."""
    cases = []
    fixed = tsiligirides(data) + oplib_small(data)
    g = [(f"{p}-seed{k}", path, k) for (p, k), path in missions.items()]
    g.sort(key=lambda t: (t[0].split("-")[0], t[2]))

    def add(planner, label, path, seed, args, compare, limit):
        key = f"{planner}/{label}/seed={seed}/limit={limit}"
        cases.append((key, planner, label, path, seed, args, compare))

    for label, path in fixed:
        for s in AUTO_SEEDS:
            add("auto", label, path, s, ["--planner", "auto", "--iterations", str(AUTO_ITERATIONS)],
                "full", f"{AUTO_ITERATIONS}it")
    for label, path, k in g:
        for s in (k, k + 1):
            add("auto", label, path, s, ["--planner", "auto", "--iterations", str(AUTO_ITERATIONS)],
                "full", f"{AUTO_ITERATIONS}it")
    exact_args = ["--planner", "exact", "--param", "warm_start=false", "--iterations", str(EXACT_NODES)]
    for label, path in fixed:
        add("exact", label, path, 1, exact_args, "full", f"{EXACT_NODES}nodes")
    for label, path, k in g:
        add("exact", label, path, k, exact_args, "full", f"{EXACT_NODES}nodes")
    warm_args = ["--planner", "exact", "--iterations", str(EXACT_NODES)]
    for label, path in tsiligirides(data):
        add("exact-warm", label, path, 1, warm_args, "proof", f"{EXACT_NODES}nodes")
    for label, path, k in g:
        add("exact-warm", label, path, k, warm_args, "proof", f"{EXACT_NODES}nodes")
    merge_args = ["--planner", "auto", "--param", "merge=1", "--time-limit", str(MERGE_SECONDS),
                  "--cpu-time"]
    for label, path, k in g:
        add("auto-merge", label, path, k, merge_args, "proof", f"{MERGE_SECONDS:g}s-cpu")
    return cases


def generate_missions(binary, workdir):
    """{(preset, k): path} and the generate records (the files' SHA-256)."""
    missions, records = {}, []
    for preset in ("G1", "G2"):
        for k in G_SEEDS:
            path = os.path.join(workdir, f"{preset}-seed{k}.json")
            subprocess.run([binary, "generate", "--preset", preset, "--seed", str(k), "--out", path],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            with open(path, "rb") as f:
                digest = hashlib.sha256(f.read()).hexdigest()
            missions[(preset, k)] = path
            records.append({"case": f"generate/{preset}-seed{k}", "planner": "generate",
                            "instance": f"{preset}-seed{k}", "seed": k, "compare": "full",
                            "sha256": digest})
    return missions, records


def run_case(binary, workdir, case):
    key, planner, label, path, seed, args, compare = case
    out = os.path.join(workdir, hashlib.sha1(key.encode()).hexdigest() + ".route.json")
    cmd = [binary, "solve", path, "--seed", str(seed), "--threads", "1", *args, "--out", out, "--quiet"]
    record = {"case": key, "planner": planner, "instance": label, "seed": seed, "compare": compare}
    started = time.monotonic()
    try:
        done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              timeout=CASE_TIMEOUT)
    except subprocess.TimeoutExpired:
        record.update(status="harness-timeout", seconds=round(time.monotonic() - started, 2))
        return record
    record["seconds"] = round(time.monotonic() - started, 2)
    if done.returncode != 0:
        record.update(status=f"exit-{done.returncode}", error=done.stderr.strip()[-300:])
        return record
    with open(out) as f:
        route = json.load(f)
    os.remove(out)
    record.update(status=route["status"], weight=route["metrics"]["weight"], route=route["route"],
                  iterations=route["iterations"], bound=route.get("bound"))
    return record


def machine():
    cpu = platform.processor() or platform.machine()
    try:
        lscpu = subprocess.run(["lscpu"], stdout=subprocess.PIPE, text=True, check=True).stdout
        m = re.search(r"^Model name:\s*(.+)$", lscpu, re.M)
        if m:
            cpu = m.group(1).strip()
    except (OSError, subprocess.CalledProcessError):
        pass
    return f"nproc {os.cpu_count()}, {cpu}"


def commit_of(binary):
    """The commit of the checkout the binary was built in (its folder's git), or 'unknown'."""
    where = os.path.dirname(os.path.realpath(binary))
    try:
        rev = subprocess.run(["git", "-C", where, "rev-parse", "--short", "HEAD"], check=True,
                             stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", where, "status", "--porcelain", "--untracked-files=no"],
                               check=True, stdout=subprocess.PIPE, text=True).stdout.strip()
        return rev + (" (with uncommitted changes)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def read_record(path):
    records = {}
    with open(path) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                r = json.loads(line)
                records[r["case"]] = r
    return records


def differences(old, new):
    """The fields in which two records of one case differ (as the case's comparison asks)."""
    if new.get("planner") == "generate":
        return [] if old.get("sha256") == new.get("sha256") else ["sha256"]
    diff = []
    if old.get("status") != new.get("status"):
        diff.append("status")
    if new.get("compare") == "proof":
        both_proven = old.get("status") == new.get("status") == "optimal"
        fields = ["weight"] if both_proven else []
    else:
        fields = ["weight", "route", "iterations", "bound"]
    for k in fields:
        a, b = old.get(k), new.get(k)
        if isinstance(a, (int, float)) and isinstance(b, (int, float)) and k in ("weight", "bound"):
            if abs(a - b) > WEIGHT_TOLERANCE:
                diff.append(k)
        elif a != b:
            diff.append(k)
    return diff


def compare(old_path, new_records, subset):
    old = read_record(old_path)
    new = {r["case"]: r for r in new_records}
    wanted = set(new) if subset else set(old) | set(new)
    bad = 0
    for key in sorted(wanted):
        if key not in old or key not in new:
            print(f"DIFF {key}: only in {'the new run' if key in new else old_path}")
            bad += 1
            continue
        fields = differences(old[key], new[key])
        if fields:
            bad += 1
            print(f"DIFF {key}: " + "; ".join(
                f"{k} {json.dumps(old[key].get(k))} -> {json.dumps(new[key].get(k))}" for k in fields))
    print(f"compared {len(wanted)} cases with {old_path}: {bad} differ")
    return bad


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("--binary", required=True, help="the auvplan binary to run")
    ap.add_argument("--out", required=True, help="the record to write")
    ap.add_argument("--compare", metavar="OTHER_FILE", help="an earlier record to diff against")
    ap.add_argument("--jobs", type=int, default=1, help="cases run at once (default 1)")
    ap.add_argument("--data", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                                   "shared", "data"),
                    help="the shared benchmark data (default ../shared/data beside the checkout)")
    ap.add_argument("--only", metavar="REGEX", help="run only the cases whose key matches")
    args = ap.parse_args()
    binary = os.path.abspath(args.binary)
    data = os.path.abspath(args.data)
    if not os.access(binary, os.X_OK):
        sys.exit(f"{binary} is not an executable")

    started = time.monotonic()
    cpu_before = os.times()
    with tempfile.TemporaryDirectory(prefix="equal_results.") as workdir:
        missions, records = generate_missions(binary, workdir)
        cases = build_cases(data, missions)
        if args.only:
            pattern = re.compile(args.only)
            cases = [c for c in cases if pattern.search(c[0])]
            records = [r for r in records if pattern.search(r["case"])]
        done = 0
        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
            futures = [pool.submit(run_case, binary, workdir, c) for c in cases]
            for f in concurrent.futures.as_completed(futures):
                r = f.result()
                done += 1
                print(f"[{done:3d}/{len(cases)}] {r['case']}: {r['status']} {r.get('weight', '')} "
                      f"({r.get('seconds', 0):.2f} s)", file=sys.stderr, flush=True)
                records.append(r)
    order = {c[0]: i for i, c in enumerate(cases)}
    records.sort(key=lambda r: (r["planner"] != "generate", order.get(r["case"], -1), r["case"]))
    wall = time.monotonic() - started
    cpu_after = os.times()
    cpu = (cpu_after.children_user - cpu_before.children_user) + (
        cpu_after.children_system - cpu_before.children_system)

    header = [
        "auvplan equal-results record (bench/equal_results.py)",
        f"binary: {binary}",
        f"commit: {commit_of(binary)}",
        f"machine: {machine()}",
        f"date: {time.strftime('%Y-%m-%d %H:%M:%S UTC', time.gmtime())}",
        "command: " + " ".join(["bench/equal_results.py", *sys.argv[1:]]),
        f"cases: {len(records)} ({len(cases)} solves); auto {AUTO_ITERATIONS} iterations, exact "
        f"{EXACT_NODES} nodes, auto-merge {MERGE_SECONDS:g} s CPU",
        f"time: {wall:.1f} s wall, {cpu:.1f} s CPU of the solves, --jobs {args.jobs}",
        "one JSON line a case; 'seconds' is informative and never compared",
    ]
    with open(args.out, "w") as f:
        for h in header:
            f.write(f"# {h}\n")
        for r in records:
            f.write(json.dumps(r, sort_keys=True) + "\n")
    print(f"wrote {args.out}: {len(records)} cases in {wall:.1f} s wall ({cpu:.1f} s CPU)")
    if args.compare:
        return 1 if compare(args.compare, records, bool(args.only)) else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
