#!/usr/bin/env python3
"""The JSON Schema of study files (resources/study.schema.json) and `protoplan validate` agree:
every shipped study and test study passes both; every mutation of a valid study that breaks the
structure the host defines fails both.

usage: check_schema.py SOURCE_DIR PROTOPLAN_EXECUTABLE PLUGIN_DIR
"""
import copy
import glob
import json
import os
import subprocess
import sys
import tempfile

import jsonschema

src, exe, plugin_dir = sys.argv[1:4]
schema = json.load(open(os.path.join(src, "resources", "study.schema.json")))
jsonschema.Draft202012Validator.check_schema(schema)
validator = jsonschema.Draft202012Validator(schema)
failures = []


def validate_cli(path):
    r = subprocess.run([exe, "validate", path], capture_output=True, text=True)
    return r.returncode, r.stderr


studies = sorted(glob.glob(os.path.join(src, "scenes", "*", "study.json")))
studies += sorted(p for p in glob.glob(os.path.join(src, "tests", "data", "studies", "*.json"))
                  if not p.endswith(".shape.json"))
assert studies, "no studies found"
for path in studies:
    doc = json.load(open(path))
    errors = [e.message for e in validator.iter_errors(doc)]
    if errors:
        failures.append(f"{path}: schema rejects a shipped study: {errors}")
    if "/tests/data/studies/peg_constant_force" in path:
        continue  # needs the out-of-tree plugin; checked by the out_of_tree_plugin test
    rc, err = validate_cli(path)
    if rc != 0:
        failures.append(f"{path}: protoplan validate rejects a shipped study ({rc}): {err}")

base = json.load(open(os.path.join(src, "scenes", "peg_removal", "study.json")))
mesh_dir = os.path.join(src, "scenes", "peg_removal")


def mutate(f):
    d = copy.deepcopy(base)
    f(d)
    return d


def drop(d, *keys):
    for k in keys[:-1]:
        d = d[k]
    del d[keys[-1]]


mutations = {
    "missing name": lambda d: drop(d, "name"),
    "unknown root key": lambda d: d.update({"scenes": {}}),
    "wrong format version": lambda d: d.update({"protoplan": 2}),
    "seed is a string": lambda d: d.update({"seed": "one"}),
    "negative seed": lambda d: d.update({"seed": -1}),
    "time step too large": lambda d: d["simulation"].update({"time_step": 0.5}),
    "record_every zero": lambda d: d["simulation"].update({"record_every": 0}),
    "unknown simulation key": lambda d: d["simulation"].update({"timestep": 0.01}),
    "no robots": lambda d: d["scene"].update({"robots": []}),
    "robot without goal": lambda d: drop(d, "scene", "robots", 0, "goal"),
    "goal position of two numbers": lambda d: d["scene"]["robots"][0]["goal"].update({"position": [0, 0]}),
    "two orientations": lambda d: d["scene"]["robots"][0]["start"].update({"rpy": [0, 0, 0], "rpy_deg": [0, 0, 0]}),
    "unknown pose key": lambda d: d["scene"]["robots"][0]["start"].update({"orientation": [1, 0, 0, 0]}),
    "mesh scale zero": lambda d: d["scene"]["robots"][0].update({"mesh": {"file": "meshes/round_peg_12mm_loose.obj", "scale": 0}}),
    "up axis x": lambda d: d["scene"]["robots"][0].update({"mesh": {"file": "meshes/round_peg_12mm_loose.obj", "up_axis": "x"}}),
    "colour out of range": lambda d: d["scene"]["obstacles"][0].update({"color": [1.5, 0, 0]}),
    "missing solver": lambda d: drop(d, "components", "solver"),
    "library path component": lambda d: d["components"].update({"collision": "./collision_fcl.so"}),
    "library key in component": lambda d: d["components"].update({"collision": {"name": "fcl", "library": "/x.so"}}),
    "constraint without type": lambda d: d["constraints"].append({"robot": "peg"}),
    "priority above one": lambda d: d["constraints"][1].update({"priority": 1.5}),
    "bad motion type": lambda d: d["scene"]["obstacles"][0].update({"motion": {"type": "teleport"}}),
    "unknown output": lambda d: d["outputs"].update({"movie": True}),
    "joint of an unknown type": lambda d: d["scene"].update({"joints": [{"name": "j", "type": "hinge", "parent": "world",
                                                                          "child": "peg", "anchor": [0, 0, 0]}]}),
    "joint without anchor": lambda d: d["scene"].update({"joints": [{"name": "j", "type": "ball", "parent": "world", "child": "peg"}]}),
    "initial contact of one name": lambda d: d["scene"].update({"allow_initial_contact": [["peg"]]}),
}
with tempfile.TemporaryDirectory(dir=mesh_dir) as tmp:
    for name, f in mutations.items():
        doc = mutate(f)
        if not list(validator.iter_errors(doc)):
            failures.append(f"mutation '{name}': the schema accepts it")
        path = os.path.join(tmp, "study.json")
        text = json.dumps(doc, indent=2).replace('"meshes/', '"../meshes/')
        open(path, "w").write(text)
        rc, err = validate_cli(path)
        if rc != 2:
            failures.append(f"mutation '{name}': protoplan validate exits {rc}, expected 2: {err}")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print(f"schema and validator agree on {len(studies)} studies and {len(mutations)} mutations")
