#!/usr/bin/env python3
# Reads a study's results.h5 (docs/results-layout.md quotes this file): every evaluation as one
# pandas DataFrame from /summary, the best design, and the rut curves of its replicates.
# Usage: scripts/read-results-example.py DIR/results.h5   (needs python3-h5py, python3-pandas)
import sys

import h5py
import pandas as pd

with h5py.File(sys.argv[1], "r") as f:
    summary = f["summary"]  # one column per field, row i = evaluation i
    table = pd.DataFrame({k: c.asstr()[()] if c.dtype.kind == "O" else c[()]
                          for k, c in summary.items()})
    variables = [k for k, c in summary.items() if c.attrs["kind"] == "variable"]
    metrics = [k for k, c in summary.items() if c.attrs["kind"] == "metric"]
    best = int(f.attrs["best_index"])  # -1 while no evaluation succeeded
    if best < 0:
        sys.exit("no successful evaluation yet")
    print("best design (evaluation %d):" % best)
    print(table.loc[best, variables + ["objective"] + metrics].to_string())
    evaluation = f["evaluations/%06d" % best]
    for r in range(evaluation.attrs["replicate_count"]):
        curve = evaluation.get("replicate_%d/series/rut_vs_cycle" % r)  # (n, 2): cycle, rut [m]
        if curve is None:
            print("replicate %d: no rut curve (not a cyclic plate test)" % r)
        else:
            cycle, rut = curve[:, 0], curve[:, 1]
            print("replicate %d: rut %.4g m after %d cycles" % (r, rut[-1], cycle[-1]))
