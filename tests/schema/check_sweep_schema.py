#!/usr/bin/env python3
"""The JSON Schema of sweep files (resources/sweep.schema.json) and `protoplan sweep` agree:
every shipped sweep passes both (--dry-run checks every variant and writes its study, which must
pass the study schema too); every mutation of a valid sweep that breaks its structure fails
both (exit 2, nothing run).

usage: check_sweep_schema.py SOURCE_DIR PROTOPLAN_EXECUTABLE
"""
import copy
import glob
import json
import os
import subprocess
import sys
import tempfile

import jsonschema

src, exe = sys.argv[1:3]
schema = json.load(open(os.path.join(src, "resources", "sweep.schema.json")))
jsonschema.Draft202012Validator.check_schema(schema)
validator = jsonschema.Draft202012Validator(schema)
study_validator = jsonschema.Draft202012Validator(json.load(open(os.path.join(src, "resources", "study.schema.json"))))
failures = []


def dry_run(path, out):
    return subprocess.run([exe, "sweep", path, "--out", out, "--dry-run"], capture_output=True, text=True)


sweeps = sorted(glob.glob(os.path.join(src, "scenes", "*", "sweep*.json")))
sweeps += sorted(glob.glob(os.path.join(src, "tests", "data", "sweeps", "sweep*.json")))
assert sweeps, "no sweep files found"
with tempfile.TemporaryDirectory() as tmp:
    for i, path in enumerate(sweeps):
        errors = [e.message for e in validator.iter_errors(json.load(open(path)))]
        if errors:
            failures.append(f"{path}: schema rejects a shipped sweep: {errors}")
        out = os.path.join(tmp, f"out{i}")
        r = dry_run(path, out)
        if r.returncode != 0:
            failures.append(f"{path}: protoplan sweep --dry-run rejects a shipped sweep ({r.returncode}): {r.stderr}")
            continue
        variants = sorted(glob.glob(os.path.join(out, "v*", "study.json")))
        if not variants:
            failures.append(f"{path}: --dry-run wrote no variant studies")
        for v in variants:
            errors = [e.message for e in study_validator.iter_errors(json.load(open(v)))]
            if errors:
                failures.append(f"{v}: the study schema rejects a variant study: {errors}")

sweep_dir = os.path.join(src, "tests", "data", "sweeps")
base = json.load(open(os.path.join(sweep_dir, "sweep_four.json")))


def mutate(f):
    d = copy.deepcopy(base)
    f(d)
    return d


mutations = {
    "missing name": lambda d: d.pop("name"),
    "missing study": lambda d: d.pop("study"),
    "wrong format version": lambda d: d.update({"protoplan_sweep": 2}),
    "unknown root key": lambda d: d.update({"axis": []}),
    "no axes": lambda d: d.update({"axes": []}),
    "bad combine": lambda d: d.update({"combine": "product"}),
    "axis without pointer": lambda d: d["axes"][0].pop("pointer"),
    "pointer not a pointer": lambda d: d["axes"][0].update({"pointer": "scene/robots"}),
    "axis without values": lambda d: d["axes"][0].pop("values"),
    "two sources": lambda d: d["axes"][0].update({"grid": {"from": 0, "to": 1, "steps": 3}}),
    "empty values": lambda d: d["axes"][0].update({"values": []}),
    "unknown axis key": lambda d: d["axes"][0].update({"valuez": [1]}),
    "grid of one step": lambda d: d["axes"][0].update({"values": None, "grid": {"from": 0.99, "to": 1.0, "steps": 1}}),
    "grid without to": lambda d: d["axes"][0].update({"values": None, "grid": {"from": 0.99, "steps": 3}}),
    "random without seed": lambda d: d["axes"][0].update(
        {"values": None, "random": {"distribution": "uniform", "low": 0.99, "high": 1.0, "count": 3}}),
    "uniform with stddev": lambda d: d["axes"][0].update(
        {"values": None, "random": {"distribution": "uniform", "low": 0.99, "high": 1.0, "stddev": 1, "count": 3, "seed": 1}}),
    "unknown distribution": lambda d: d["axes"][0].update(
        {"values": None, "random": {"distribution": "gamma", "count": 3, "seed": 1}}),
    "bad mode": lambda d: d["axes"][0].update({"mode": "scale"}),
    "set not an object": lambda d: d.update({"set": [1]}),
}
with tempfile.TemporaryDirectory(dir=sweep_dir) as tmp:
    for name, f in mutations.items():
        doc = mutate(f)
        for a in doc.get("axes", []):
            if a.get("values", 0) is None:
                del a["values"]
        if not list(validator.iter_errors(doc)):
            failures.append(f"mutation '{name}': the schema accepts it")
        path = os.path.join(tmp, "sweep.json")
        open(path, "w").write(json.dumps(doc, indent=2).replace('"peg_short.json"', '"../peg_short.json"'))
        r = dry_run(path, os.path.join(tmp, "out"))
        if r.returncode != 2:
            failures.append(f"mutation '{name}': protoplan sweep exits {r.returncode}, expected 2: {r.stderr}")
        elif ": error: " not in r.stderr:
            failures.append(f"mutation '{name}': no located error: {r.stderr}")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print(f"sweep schema and protoplan sweep agree on {len(sweeps)} sweeps and {len(mutations)} mutations")
