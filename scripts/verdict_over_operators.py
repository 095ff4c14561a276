#!/usr/bin/python3
"""A haptic sweep's stability verdicts judged over the operator (issue 24).

Reads a merged sweep (`spmtwin merge ... --out SWEEP.json`) whose grid has `hand.operator`,
groups its points by every other key (a cell), and says per cell whether it is stable for every
operator (each run's `teleop.stability.stable` = 1), with each operator's oscillation (%) and
the hand port's net work and most received (`hand_port.work_J`, `hand_port.received_max_J`).
Writes OUT.md (a table) and OUT.json; exits 0, or 2 on bad input (a file that is not a merged
sweep, a sweep without the operator key or with one operator, a cell missing an operator, a failed
run).
Usage: verdict_over_operators.py SWEEP.json OUT   (writes OUT.md and OUT.json)
"""
import json
import os
import sys

OPERATOR_KEY = "hand.operator"


def refuse(message):
    print(f"verdict_over_operators: {message}", file=sys.stderr)
    sys.exit(2)


def figure(point, name, path):
    f = point["figures"].get(name)
    if f is None or f.get("mean") is None:
        refuse(f"{path}: point {point['point']} has no figure '{name}' (a run without the teleop "
               "controller's stability window?)")
    return f["mean"]


def cells_of(sweep, path):
    if not isinstance(sweep, dict) or "points" not in sweep or "keys" not in sweep:
        refuse(f"{path}: not a merged sweep (no 'points' and 'keys'): make it with spmtwin merge")
    if OPERATOR_KEY not in sweep["keys"]:
        refuse(f"{path}: the sweep's grid has no '{OPERATOR_KEY}' (its keys: "
               f"{', '.join(sweep['keys'])})")
    operators = []
    cells = {}
    for point in sweep["points"]:
        if point["runs_not_ok"]:
            refuse(f"{path}: point {point['point']} has {point['runs_not_ok']} runs not ok: no "
                   "verdict from a failed run")
        keys = dict(point["keys"])
        operator = keys.pop(OPERATOR_KEY)
        if operator not in operators:
            operators.append(operator)
        cell = tuple(sorted(keys.items()))
        cells.setdefault(cell, {})[operator] = {
            "stable": figure(point, "teleop.stability.stable", path) == 1.0,
            "oscillation_percent": figure(point, "teleop.stability.oscillation_percent", path),
            "hand_work_J": figure(point, "hand_port.work_J", path),
            "hand_received_max_J": figure(point, "hand_port.received_max_J", path),
        }
    if len(operators) < 2:
        refuse(f"{path}: only one operator ({', '.join(operators)}): a verdict over the operator "
               "needs at least two")
    for cell, by_operator in cells.items():
        missing = [o for o in operators if o not in by_operator]
        if missing:
            refuse(f"{path}: the cell {dict(cell)} has no run for {', '.join(missing)}")
    return operators, cells


def cell_order(cell):
    """Cells in the order of their keys' values, numbers by value."""
    def value(text):
        try:
            return (0, float(text), "")
        except ValueError:
            return (1, 0.0, text)
    return tuple(value(v) for _, v in cell)


def write(path, text):
    tmp = path + ".part"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def main():
    if len(sys.argv) != 3:
        refuse("usage: verdict_over_operators.py SWEEP.json OUT")
    path, out = sys.argv[1], sys.argv[2]
    if os.path.abspath(out + ".json") == os.path.abspath(path):
        refuse(f"{out}.json would overwrite the sweep it reads: choose another OUT")
    try:
        with open(path) as f:
            sweep = json.load(f)
    except (OSError, json.JSONDecodeError) as error:
        refuse(f"{path}: {error}")
    operators, cells = cells_of(sweep, path)
    report = {"sweep": sweep.get("sweep"), "operators": operators, "cells": []}
    keys = [k for k in sweep["keys"] if k != OPERATOR_KEY]
    lines = ["| " + " | ".join(keys + operators + ["stable for every operator"]) + " |",
             "|" + " --- |" * (len(keys) + len(operators) + 1)]
    for cell in sorted(cells, key=cell_order):
        by_operator = cells[cell]
        holds = all(r["stable"] for r in by_operator.values())
        report["cells"].append({"keys": dict(cell), "stable_for_every_operator": holds,
                                "by_operator": by_operator})
        values = dict(cell)
        row = [values[k] for k in keys]
        for o in operators:
            r = by_operator[o]
            row.append(f"{'stable' if r['stable'] else '**not stable**'} "
                       f"{r['oscillation_percent']:.1f} %, {1e3 * r['hand_work_J']:+.2f} mJ net, "
                       f"{1e6 * r['hand_received_max_J']:.1f} uJ received")
        row.append("yes" if holds else "no")
        lines.append("| " + " | ".join(row) + " |")
    held = sum(c["stable_for_every_operator"] for c in report["cells"])
    report["cells_stable_for_every_operator"] = held
    summary = f"{held} of {len(cells)} cells stable for every operator ({', '.join(operators)})"
    write(out + ".json", json.dumps(report, indent=2) + "\n")
    write(out + ".md", f"# {sweep.get('sweep')}: the verdict over the operator\n\n{summary}.\n\n"
          + "\n".join(lines) + "\n")
    print(summary)


if __name__ == "__main__":
    main()
