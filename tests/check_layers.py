#!/usr/bin/env python3
"""The layers of ARCHITECTURE.md are the tree's: every folder of src/ is a
layer or a front end named there; a file includes only its own layer and
lower ones (the numbered list); the front ends include only the folders
ARCHITECTURE.md allows them. Fails, listing file:line, otherwise.
Usage: check_layers.py [repository root]"""
import os
import re
import sys

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
architecture = open(os.path.join(root, "ARCHITECTURE.md")).read()

layers = {name: int(n) for n, name in re.findall(r"^(\d+)\. `(\w+)`", architecture, re.M)}
front = re.search(r"^Front ends: (.+?) include (.+?) only", architecture, re.M)
if not layers or not front:
    sys.exit("check_layers: ARCHITECTURE.md lists no numbered layers or no 'Front ends: ... include ... only' line")
front_ends = re.findall(r"`(\w+)`", front.group(1))
allowed = set(re.findall(r"`(\w+)/`", front.group(2)))

failures = []
src = os.path.join(root, "src")
for folder in sorted(os.listdir(src)):
    if not os.path.isdir(os.path.join(src, folder)):
        continue
    if folder not in layers and folder not in front_ends:
        failures.append(f"src/{folder}: not a layer or front end of ARCHITECTURE.md")
        continue
    for name in sorted(os.listdir(os.path.join(src, folder))):
        path = os.path.join(src, folder, name)
        for number, line in enumerate(open(path), 1):
            m = re.match(r'\s*#include "(\w+)/', line)
            if not m or m.group(1) == folder:
                continue
            target = m.group(1)
            where = f"src/{folder}/{name}:{number}"
            if folder in front_ends:
                if target not in allowed:
                    failures.append(f"{where}: the front end {folder} includes {target}/ (allowed: {sorted(allowed)})")
            elif target not in layers:
                failures.append(f"{where}: {folder} (layer {layers[folder]}) includes the front end {target}/")
            elif layers[target] > layers[folder]:
                failures.append(f"{where}: {folder} (layer {layers[folder]}) includes {target} (layer {layers[target]})")

for f in failures:
    print("FAIL:", f)
print(f"check_layers: {len(layers)} layers, front ends {front_ends}; {len(failures)} failure(s)")
sys.exit(1 if failures else 0)
