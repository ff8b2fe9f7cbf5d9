"""Reading and writing the reference files (tests/data/reference/*.json).

One file per case: its command, its resolved config (md/aqs), the code
version, pair-kernel path and compiler that made it, and its quantities.
JSON floats are written with repr, so they read back to the same bits.
Lists of numbers stay on one line (a row of positions, a column of a
series), which keeps the files short and their diffs readable.
"""
import json
import os

REGENERATE = "scripts/regenerate_reference.sh build/granflow"


def _dump(value, indent=0):
    pad = " " * indent
    if isinstance(value, dict):
        if not value:
            return "{}"
        items = [f'{pad} {json.dumps(k)}: {_dump(v, indent + 1)}' for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(value, list) and any(isinstance(v, (dict, list)) for v in value):
        items = [f"{pad} {_dump(v, indent + 1)}" for v in value]
        return "[\n" + ",\n".join(items) + "\n" + pad + "]"
    return json.dumps(value, allow_nan=True)


def path(directory, name):
    return os.path.join(directory, name + ".json")


def write_case(directory, name, record):
    os.makedirs(directory, exist_ok=True)
    tmp = path(directory, name) + ".tmp"
    with open(tmp, "w") as f:
        f.write(_dump(record) + "\n")
    os.replace(tmp, path(directory, name))


def read_case(directory, name):
    p = path(directory, name)
    if not os.path.exists(p):
        raise FileNotFoundError(f"reference file '{p}' is missing: make it with {REGENERATE}")
    with open(p) as f:
        return json.load(f)
