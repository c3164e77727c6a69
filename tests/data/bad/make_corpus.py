#!/usr/bin/env python3
"""Regenerates the malformed-mission corpus and its manifest expected.txt.

Each case is one mutation of a small valid mission. expected.txt lists, per file, the JSON
path the error must name ("-" for none) and a substring of the problem; tests/io and
tests/cli read it. Run from anywhere: python3 tests/data/bad/make_corpus.py
"""
import copy
import json
import os

HERE = os.path.dirname(os.path.abspath(__file__))

BASE = {
    "format": "auvplan-mission/1",
    "name": "base",
    "vehicle": {"speed": 2.0},
    "time_available": 3600,
    "start": "s",
    "destination": "d",
    "waypoints": [
        {"id": "s", "x": 0, "y": 0, "z": 10},
        {"id": "a", "x": 300, "y": 400, "z": 10},
        {"id": "b", "x": 600, "y": 0, "z": 10},
        {"id": "d", "x": 900, "y": 400, "z": 10},
    ],
    "edges": [
        {"from": "s", "to": "a", "task": {"id": "t1", "priority": 5, "risk": 2, "duration": 100}},
        {"from": "a", "to": "b", "task": {"id": "t2", "priority": 3, "risk": 1.5, "duration": 50}},
        {"from": "b", "to": "d"},
        {"from": "s", "to": "b"},
        {"from": "a", "to": "d", "task": {"id": "t3", "priority": 4, "risk": 4}},
    ],
}

cases = []  # (file, path, substring, content)


def mutate(name, path, substring, fn):
    doc = copy.deepcopy(BASE)
    fn(doc)
    cases.append((name, path, substring, json.dumps(doc, indent=2) + "\n"))


def raw(name, path, substring, text):
    cases.append((name, path, substring, text))


def setk(*keys_and_value):
    *keys, value = keys_and_value

    def fn(doc):
        obj = doc
        for k in keys[:-1]:
            obj = obj[k]
        obj[keys[-1]] = value
    return fn


def delk(*keys):
    def fn(doc):
        obj = doc
        for k in keys[:-1]:
            obj = obj[k]
        del obj[keys[-1]]
    return fn


def rename(keys, old, new):
    def fn(doc):
        obj = doc
        for k in keys:
            obj = obj[k]
        items = [(new if k == old else k, v) for k, v in obj.items()]
        obj.clear()
        obj.update(items)
    return fn


base_text = json.dumps(BASE, indent=2)

# Syntax and document shape.
raw("syntax_trailing_comma.json", "-", "invalid JSON: parse error at line",
    '{"format": "auvplan-mission/1", "name": "x",}\n')
raw("syntax_truncated.json", "-", "unexpected end of input", base_text[: base_text.index('"edges"')])
raw("syntax_nan_literal.json", "$.vehicle.speed", "invalid JSON",
    base_text.replace('"speed": 2.0', '"speed": NaN'))
raw("syntax_single_quotes.json", "-", "invalid JSON", "{'format': 'auvplan-mission/1'}\n")
raw("empty.json", "-", "empty file", "")
raw("blank.json", "-", "empty file", "  \n\t\n")
raw("not_object_array.json", "$", "expected an object, got array", "[1, 2, 3]\n")
raw("not_object_string.json", "$", "expected an object, got string", '"auvplan-mission/1"\n')
raw("not_object_number.json", "$", "expected an object, got number", "42\n")
raw("duplicate_json_key.json", "$.vehicle.speed", "duplicate key",
    base_text.replace('"speed": 2.0', '"speed": 2.0, "speed": 3.0'))
raw("deeply_nested.json", "$.description" + "[0]" * 11 + "...", "nested deeper than 256 levels",
    base_text.replace('"name": "base"', '"description": ' + "[" * 5000 + "]" * 5000))
raw("number_overflow.json", "$.vehicle.speed", "number overflow",
    base_text.replace('"speed": 2.0', '"speed": 1e400'))

# Format string.
mutate("format_wrong_version.json", "$.format", 'expected "auvplan-mission/1", got "auvplan-mission/2"',
       setk("format", "auvplan-mission/2"))
mutate("format_route_file.json", "$.format", 'got "auvplan-route/1"', setk("format", "auvplan-route/1"))
mutate("format_not_string.json", "$.format", "expected a string, got number", setk("format", 1))

# Missing required keys, at every level.
for key in ["format", "vehicle", "time_available", "start", "destination", "waypoints", "edges"]:
    mutate(f"missing_{key}.json", f"$.{key}", "missing required key", delk(key))
mutate("missing_vehicle_speed.json", "$.vehicle.speed", "missing required key", delk("vehicle", "speed"))
mutate("missing_waypoint_id.json", "$.waypoints[1].id", "missing required key", delk("waypoints", 1, "id"))
mutate("missing_waypoint_x.json", "$.waypoints[2].x", "missing required key", delk("waypoints", 2, "x"))
mutate("missing_waypoint_y.json", "$.waypoints[2].y", "missing required key", delk("waypoints", 2, "y"))
mutate("missing_edge_from.json", "$.edges[0].from", "missing required key", delk("edges", 0, "from"))
mutate("missing_edge_to.json", "$.edges[3].to", "missing required key", delk("edges", 3, "to"))
mutate("missing_task_priority.json", "$.edges[1].task.priority", "missing required key",
       delk("edges", 1, "task", "priority"))
mutate("missing_task_risk.json", "$.edges[0].task.risk", "missing required key",
       delk("edges", 0, "task", "risk"))

# Wrong types.
mutate("type_speed_string.json", "$.vehicle.speed", "expected a number, got string", setk("vehicle", "speed", "2"))
mutate("type_vehicle_number.json", "$.vehicle", "expected an object, got number", setk("vehicle", 2.0))
mutate("type_time_available_bool.json", "$.time_available", "expected a number, got boolean",
       setk("time_available", True))
mutate("type_waypoints_object.json", "$.waypoints", "expected an array, got object", setk("waypoints", {}))
mutate("type_edges_null.json", "$.edges", "expected an array, got null", setk("edges", None))
mutate("type_waypoint_not_object.json", "$.waypoints[0]", "expected an object, got number",
       setk("waypoints", 0, 7))
mutate("type_edge_not_object.json", "$.edges[4]", "expected an object, got array", setk("edges", 4, ["a", "d"]))
mutate("type_waypoint_id_float.json", "$.waypoints[1].id", "non-integer number 1.5", setk("waypoints", 1, "id", 1.5))
mutate("type_waypoint_id_bool.json", "$.waypoints[1].id", "expected a string or integer id, got boolean",
       setk("waypoints", 1, "id", False))
mutate("type_waypoint_id_empty.json", "$.waypoints[1].id", "must not be empty", setk("waypoints", 1, "id", ""))
mutate("type_start_array.json", "$.start", "expected a string or integer id, got array", setk("start", ["s"]))
mutate("type_x_null.json", "$.waypoints[3].x", "expected a number, got null", setk("waypoints", 3, "x", None))
mutate("type_z_string.json", "$.waypoints[0].z", "expected a number, got string", setk("waypoints", 0, "z", "10 m"))
mutate("type_task_string.json", "$.edges[0].task", "expected an object, got string", setk("edges", 0, "task", "survey"))
mutate("type_priority_string.json", "$.edges[1].task.priority", "expected a number, got string",
       setk("edges", 1, "task", "priority", "high"))
mutate("type_allow_transit_string.json", "$.allow_transit", "expected true or false, got string",
       setk("allow_transit", "yes"))
mutate("type_name_number.json", "$.name", "expected a string, got number", setk("name", 5))

# Unknown (misspelt) keys at every level.
mutate("unknown_top_key.json", "$.time_availble", 'did you mean "time_available"',
       rename([], "time_available", "time_availble"))
mutate("unknown_top_key_far.json", "$.comment", "unknown key; expected one of", setk("comment", "hello"))
mutate("unknown_vehicle_key.json", "$.vehicle.sped", 'did you mean "speed"', rename(["vehicle"], "speed", "sped"))
mutate("unknown_waypoint_key.json", "$.waypoints[2].zz", 'did you mean "z"', rename(["waypoints", 2], "z", "zz"))
mutate("unknown_edge_key.json", "$.edges[2].form", 'did you mean "from"', rename(["edges", 2], "from", "form"))
mutate("unknown_task_key.json", "$.edges[0].task.priorty", 'did you mean "priority"',
       rename(["edges", 0, "task"], "priority", "priorty"))
mutate("unknown_waypoint_task_key.json", "$.waypoints[1].task.risc", 'did you mean "risk"',
       setk("waypoints", 1, "task", {"priority": 1, "risc": 2}))

# Unknown ids.
mutate("unknown_id_edge_from.json", "$.edges[1].from", 'unknown waypoint id "q"', setk("edges", 1, "from", "q"))
mutate("unknown_id_edge_to.json", "$.edges[4].to", 'unknown waypoint id "D"', setk("edges", 4, "to", "D"))
mutate("unknown_id_start.json", "$.start", 'unknown waypoint id "start"', setk("start", "start"))
mutate("unknown_id_destination.json", "$.destination", 'unknown waypoint id "7"', setk("destination", 7))

# Duplicates and self-loops.
mutate("duplicate_waypoint_id.json", "$.waypoints[2].id", 'duplicate waypoint id "a" (also $.waypoints[1])',
       setk("waypoints", 2, "id", "a"))


def int_and_string_ids(doc):
    doc["waypoints"][1]["id"] = 1
    doc["waypoints"][2]["id"] = "1"


mutate("duplicate_waypoint_id_int_string.json", "$.waypoints[2].id", 'duplicate waypoint id "1"', int_and_string_ids)
mutate("duplicate_edge.json", "$.edges[5]", 'duplicate edge "s"-"a" (also $.edges[0]',
       lambda d: d["edges"].append({"from": "s", "to": "a"}))
mutate("duplicate_edge_reversed.json", "$.edges[5]", 'duplicate edge "d"-"b" (also $.edges[2]',
       lambda d: d["edges"].append({"from": "d", "to": "b"}))
mutate("duplicate_task_id.json", "$.edges[1].task.id", 'duplicate task id "t1"', setk("edges", 1, "task", "id", "t1"))
mutate("self_loop.json", "$.edges[5]", 'self-loop on waypoint "b"', lambda d: d["edges"].append({"from": "b", "to": "b"}))

# Out-of-range numbers.
mutate("speed_zero.json", "$.vehicle.speed", "must be > 0, got 0", setk("vehicle", "speed", 0))
mutate("speed_negative.json", "$.vehicle.speed", "must be > 0, got -2", setk("vehicle", "speed", -2))
mutate("time_available_zero.json", "$.time_available", "must be > 0, got 0", setk("time_available", 0))
mutate("time_available_negative.json", "$.time_available", "must be > 0, got -3600", setk("time_available", -3600))
mutate("risk_zero.json", "$.edges[0].task.risk", "must be a percentage in (0, 100], got 0",
       setk("edges", 0, "task", "risk", 0))
mutate("risk_over_100.json", "$.edges[1].task.risk", "must be a percentage in (0, 100], got 100.5",
       setk("edges", 1, "task", "risk", 100.5))
mutate("priority_negative.json", "$.edges[4].task.priority", "must be >= 0, got -1",
       setk("edges", 4, "task", "priority", -1))
mutate("duration_negative.json", "$.edges[0].task.duration", "must be >= 0 seconds, got -100",
       setk("edges", 0, "task", "duration", -100))
mutate("node_task_risk_zero.json", "$.waypoints[1].task.risk", "must be a percentage in (0, 100]",
       setk("waypoints", 1, "task", {"priority": 1, "risk": 0}))
mutate("huge_coordinates.json", "$.edges[0]", 'distance "s"-"a" overflows',
       lambda d: (d["waypoints"][0].update(x=-1e308), d["waypoints"][1].update(x=1e308)))
mutate("huge_speed_tiny.json", "$.edges[0]", "overflows", setk("vehicle", "speed", 1e-320))
# priority / risk reaches the exact planner's LP, whose solver aborts on coefficients >= 1e25.
mutate("weight_too_large.json", "$.edges[0].task.priority",
       "exceeds 1000000000000 (priority 5, risk 1e-25)", setk("edges", 0, "task", "risk", 1e-25))

# Empty graph.
mutate("empty_waypoints.json", "$.waypoints", "at least one waypoint", setk("waypoints", []))
mutate("empty_edges.json", "$.edges", "at least one edge", setk("edges", []))

# Frames: lat/lon and x/y.
mutate("latlon_and_xy_in_waypoint.json", "$.waypoints[0]", "either x/y/z or lat/lon/depth, not both",
       lambda d: d["waypoints"][0].update(lat=43.0, lon=5.0))


def mixed_frames(doc):
    doc["origin"] = {"lat": 43.0, "lon": 5.0}
    doc["waypoints"][1] = {"id": "a", "lat": 43.001, "lon": 5.001, "depth": 10}


mutate("latlon_mixed_frames.json", "$.waypoints", "mixed frames: 1 of 4 waypoints use lat/lon", mixed_frames)


def latlon_no_origin(doc):
    for k, w in enumerate(doc["waypoints"]):
        doc["waypoints"][k] = {"id": w["id"], "lat": 43.0 + 0.001 * k, "lon": 5.0, "depth": 10}


mutate("latlon_without_origin.json", "$.origin", "need a mission origin", latlon_no_origin)


def lat_out_of_range(doc):
    latlon_no_origin(doc)
    doc["origin"] = {"lat": 43.0, "lon": 5.0}
    doc["waypoints"][2]["lat"] = 95.0


mutate("lat_out_of_range.json", "$.waypoints[2].lat", "must be in [-90, 90], got 95", lat_out_of_range)
mutate("depth_with_xy.json", "$.waypoints[0].depth", "depth goes with lat/lon",
       lambda d: d["waypoints"][0].update(depth=5))

# Binary garbage (starts like JSON so that every reader sees it as a mission).
raw("binary_garbage.json", "-", "invalid JSON",
    '{"format": "auvplan-mission/1", ' + "".join(chr((k * 37 + 11) % 256) for k in range(300)))

with open(os.path.join(HERE, "expected.txt"), "w") as manifest:
    manifest.write("# file<TAB>JSON path the message names (- for none)<TAB>substring of the problem\n")
    for name, path, substring, content in cases:
        with open(os.path.join(HERE, name), "w", encoding="latin-1" if name == "binary_garbage.json" else "utf-8") as f:
            f.write(content)
        manifest.write(f"{name}\t{path}\t{substring}\n")
print(len(cases), "cases")
