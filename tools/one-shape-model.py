#!/usr/bin/env python3
"""Projects the time of one `rsym detect` at more threads, stage by stage, from the parallel
structure a run records in its /timing group (docs/FORMAT.md, docs/SCALING.md "The one-shape
model").

  tools/one-shape-model.py ONE.h5 [TWO.h5] [--threads 2,16,64] [--writer-serial F]

ONE.h5 is a run at --threads 1 (its job times are the work); TWO.h5, optional, the same run
at --threads 2, which gives the serial fraction of the stages whose parallel loops are not
recorded job by job (candidates, embedding, the symmetry maps outside their regrowth waves) and
the measured 2-thread efficiency beside the model's. Without TWO.h5 those parts are taken as
perfectly parallel (an optimistic bound).

Per stage, with p threads:
  - stages recorded in waves of jobs (geodesics, slippage, region_growing, the regrowth waves of
    symmetry_maps): serial + max(critical, task / p), where critical sums the longest job of
    each wave; the geodesic stage takes at least the writer's serial part of compressing and
    writing its rows, --writer-serial (default 0.1) times geodesics_beside_seconds (the
    compression runs on any free thread, the HDF5 calls one at a time);
  - read, prepare, sample and write: serial (one task per shape, or the serial writer);
  - the rest: Amdahl, T1 (e + (1 - e) / p), e from the two runs.
Every job of a wave is taken as starting together and each wave's jobs as perfectly balanced
beyond its longest one, so the projection is an upper bound on the speedup.
Needs h5py (Debian: python3-h5py).
"""
import argparse
import sys

import h5py

STAGES = ["read", "prepare", "sample", "geodesics", "slippage", "candidates", "region_growing",
          "symmetry_maps", "embedding", "write"]
SERIAL = {"read", "prepare", "sample", "write"}
WAVES = {"geodesics", "slippage", "region_growing", "symmetry_maps"}


def timing(path):
    with h5py.File(path, "r") as f:
        if "timing" not in f:
            sys.exit(f"one-shape-model: {path}: no /timing group")
        return {k: float(v) for k, v in f["timing"].attrs.items()}


def amdahl_fraction(t1, t2):
    """Serial fraction e from T(2) = T1 (e + (1 - e) / 2), clamped to [0, 1]."""
    if t1 <= 0:
        return 0.0
    return min(1.0, max(0.0, 2.0 * t2 / t1 - 1.0))


def wave_time(t, stage, p, writer_serial):
    task = t.get(f"{stage}_task_seconds", 0.0)
    critical = t.get(f"{stage}_critical_seconds", 0.0)
    serial = t.get(f"{stage}_serial_seconds", 0.0)
    beside = t.get(f"{stage}_beside_seconds", 0.0)
    # The work beside the waves (the writer's compression) runs on any free thread, and all of it
    # shares the p threads with the jobs; its HDF5 calls stay one at a time.
    return max(serial + max(critical, (task + beside) / p), writer_serial * beside)


def project(one, two, p, writer_serial):
    """{stage: projected seconds at p threads}."""
    out = {}
    for stage in STAGES:
        t1 = one.get(f"{stage}_seconds", 0.0)
        if stage in SERIAL:
            out[stage] = t1
            continue
        recorded = 0.0
        modelled = 0.0
        if stage in WAVES and f"{stage}_waves" in one:
            recorded = (one.get(f"{stage}_task_seconds", 0.0) + one.get(f"{stage}_serial_seconds", 0.0) +
                        one.get(f"{stage}_beside_seconds", 0.0))
            modelled = wave_time(one, stage, p, writer_serial)
        rest1 = max(0.0, t1 - recorded)
        e = 0.0
        if two is not None and rest1 > 0.05 * t1:
            rest2 = max(0.0, two.get(f"{stage}_seconds", 0.0) - wave_time(one, stage, 2, writer_serial)
                        if recorded else two.get(f"{stage}_seconds", 0.0))
            e = amdahl_fraction(rest1, rest2)
        out[stage] = modelled + rest1 * (e + (1.0 - e) / p)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("one")
    parser.add_argument("two", nargs="?")
    parser.add_argument("--threads", default="2,16,64")
    parser.add_argument("--writer-serial", type=float, default=0.1)
    args = parser.parse_args()
    one = timing(args.one)
    two = timing(args.two) if args.two else None
    threads = [int(x) for x in args.threads.split(",")]
    projections = {p: project(one, two, p, args.writer_serial) for p in threads}
    head = "| stage | 1 thread (s) | " + (" 2 threads measured (eff.) |" if two else "") + \
        "".join(f" {p} threads model (eff.) |" for p in threads)
    print(head)
    print("|---" * (head.count("|") - 1) + "|")
    total1 = sum(one.get(f"{s}_seconds", 0.0) for s in STAGES)
    for stage in STAGES + ["total"]:
        t1 = total1 if stage == "total" else one.get(f"{stage}_seconds", 0.0)
        row = f"| {stage} | {t1:.2f} |"
        if two:
            t2 = sum(two.get(f"{s}_seconds", 0.0) for s in STAGES) if stage == "total" else \
                two.get(f"{stage}_seconds", 0.0)
            row += f" {t2:.2f} ({t1 / (2 * t2):.2f}) |" if t2 > 0 else " - |"
        for p in threads:
            tp = sum(projections[p].values()) if stage == "total" else projections[p][stage]
            row += f" {tp:.2f} ({t1 / (p * tp):.2f}) |" if tp > 0 else " - |"
        print(row)
    waves = {s: int(one[f"{s}_waves"]) for s in WAVES if f"{s}_waves" in one}
    print("\nwaves per stage: " + ", ".join(f"{s} {n} ({int(one[s + '_tasks'])} jobs, longest jobs "
                                            f"{one[s + '_critical_seconds']:.2f} s)" for s, n in sorted(waves.items())))


if __name__ == "__main__":
    main()
