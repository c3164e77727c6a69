#!/usr/bin/env python3
"""Writes the G2-style current study missions of docs/environment.md into DIR:
g2_still.json (no current) and g2_current.json (the same mission in g2_current.nc's jet).
100 waypoints in a 10 x 10 km square, 4886 of the 4950 possible edges, a task on every
edge, 7 hours available (the paper's G2). Deterministic (seeded)."""
import json
import random
import sys

out = sys.argv[1] if len(sys.argv) > 1 else "."
rng = random.Random(2)
wps = [{"id": 1, "x": 300.0, "y": 300.0, "z": 10.0}]
for k in range(2, 100):
    wps.append({"id": k, "x": round(rng.uniform(0, 10000), 1), "y": round(rng.uniform(0, 10000), 1),
                "z": round(rng.uniform(5, 100), 1)})
wps.append({"id": 100, "x": 9700.0, "y": 9700.0, "z": 10.0})
pairs = [(a, b) for a in range(1, 101) for b in range(a + 1, 101)]
drop = set(rng.sample(range(len(pairs)), len(pairs) - 4886))
edges = []
for k, (a, b) in enumerate(pairs):
    if k in drop:
        continue
    edges.append({"from": a, "to": b, "task": {"priority": rng.randint(1, 10), "risk": rng.randint(1, 100),
                                               "duration": rng.randint(0, 300)}})
base = {"format": "auvplan-mission/1", "name": "g2-current-study", "vehicle": {"speed": 1.5},
        "time_available": 25200, "origin": {"lat": 43.0, "lon": -70.0}, "start": 1, "destination": 100,
        "waypoints": wps, "edges": edges}
with open(f"{out}/g2_still.json", "w") as f:
    json.dump(base, f)
base["currents"] = {"type": "netcdf", "file": "g2_current.nc"}
with open(f"{out}/g2_current.json", "w") as f:
    json.dump(base, f)
print(f"wrote {out}/g2_still.json and g2_current.json: {len(wps)} waypoints, {len(edges)} edges")
