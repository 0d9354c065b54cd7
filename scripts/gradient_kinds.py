#!/usr/bin/env python3
"""Median relative gradient error per kind of pose, from gradients_detail.csv
(written by `guidefield gradients`), as a Markdown table.

usage: scripts/gradient_kinds.py OUT/gradients_detail.csv
"""
import csv
import statistics
import sys
from collections import defaultdict

KINDS = ["open", "wall", "silhouette", "camera", "texture_switch", "outside"]
rows = defaultdict(lambda: defaultdict(list))
low = defaultdict(lambda: defaultdict(int))
order = []
with open(sys.argv[1], newline="") as f:
    for r in csv.DictReader(f):
        key = (r["method"], r["parameters"])
        if key not in rows:
            order.append(key)
        rows[key][r["kind"]].append(float(r["gradient_rel_error"]))
        if r["confidence"] not in ("exact", "high"):
            low[key][r["kind"]] += 1
print("| method | setting | " + " | ".join(k.replace("_", " ") for k in KINDS) + " |")
print("|---|---|" + "---|" * len(KINDS))
for key in order:
    cells = []
    for k in KINDS:
        v = rows[key][k]
        cell = f"{statistics.median(v):.3f}" if v else "–"
        if low[key][k]:
            cell += f" ({low[key][k]} low)"
        cells.append(cell)
    print(f"| {key[0]} | {key[1]} | " + " | ".join(cells) + " |")
