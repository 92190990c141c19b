#!/usr/bin/env python3
"""The slippability classes of a batch, per set and scale, as a Markdown table.

    tools/slippage-table.py RESULTS [--names tosca_isometric=TOSCA,...]

Reads RESULTS/summary.ndjson (docs/BATCH.md): for every shape whose latest record is done (or
skipped_resume), the samples of each class 0..3 at each scale (its "scales" list, or its one
"counts" with the radius fraction of its parameters). Prints one row per set: the number of
shapes and, per radius fraction, the mean over the shapes of the share of samples that are 0-,
1-, 2- and 3-slippable, in percent (each shape weighs the same, whatever its sample count).
"""
import json
import sys
from collections import defaultdict


def latest_records(path):
    """The last complete record of every (set, shape), in file order."""
    records = {}
    with open(path) as f:
        for line in f:
            line = line.strip()
            try:
                record = json.loads(line)
            except json.JSONDecodeError:
                continue  # a line cut by a kill
            records[(record["set"], record["shape"])] = record
    return records.values()


def main(argv):
    if not argv or argv[0].startswith("-"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    names = {}
    if len(argv) == 3 and argv[1] == "--names":
        names = dict(item.split("=", 1) for item in argv[2].split(","))
    shares = defaultdict(lambda: defaultdict(list))  # set -> fraction -> [shares per shape]
    shapes = defaultdict(int)
    for record in latest_records(argv[0] + "/summary.ndjson"):
        if record["status"] not in ("done", "skipped_resume"):
            continue
        scales = record.get("scales") or [
            {"radius_fraction": record["parameters"]["radius_fraction"], "counts": record["counts"]}]
        shapes[record["set"]] += 1
        for scale in scales:
            classes = scale["counts"]["slippability"]
            total = sum(classes)
            if total:
                shares[record["set"]][scale["radius_fraction"]].append([100.0 * c / total for c in classes])
    fractions = sorted({f for by_set in shares.values() for f in by_set})
    print("| set (shapes) | " + " | ".join(f"r = {f:g} R" for f in fractions) + " |")
    print("|---|" + "---|" * len(fractions))
    for name in sorted(shares):
        cells = []
        for f in fractions:
            rows = shares[name].get(f, [])
            mean = [sum(r[c] for r in rows) / len(rows) for c in range(4)] if rows else None
            cells.append(" / ".join(f"{m:.0f}" for m in mean) if mean else "-")
        print(f"| {names.get(name, name)} ({shapes[name]}) | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
