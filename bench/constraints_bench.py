# SPDX-License-Identifier: GPL-3.0-or-later
"""Constrained step time (issue 4): a 64x64 bicubic net with 20 % of its
control points fixed against the same net unconstrained (the peer, same run).
Fewer degrees of freedom should mean faster steps, not slower. Prints JSON and
writes bench/results/constraints_bench.json."""

import json
import os
import statistics
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
sys.path.insert(0, HERE)

import DNurbsWorkbench.solver as S  # noqa: E402
from solver_bench import net  # noqa: E402


def rate(sim, steps=5, batches=8):
    sim.step(2)
    out = []
    for _ in range(batches):
        t = time.perf_counter()
        sim.step(steps)
        out.append(steps / (time.perf_counter() - t))
    return statistics.median(out)


THREADS = int(os.environ.get("DNURBS_BENCH_THREADS", "1"))


def main():
    n = 64
    rows = []
    rng = np.random.RandomState(0)
    fixed = np.sort(rng.choice(n * n, size=n * n // 5, replace=False))
    for weights in ("frozen", "dynamic"):
        for label, idx in (("unconstrained", None), ("20% fixed", fixed)):
            s = net(n, 1.0)
            C = S.Constraints(s)
            if idx is not None:
                C.fix(idx)
            sim = S.Simulation(s, S.Material(), C, dt=0.01, weights=weights, threads=THREADS)
            sim.add_spring(0.5, 0.5, [32.0, 32.0, 20.0], 10.0)
            r = rate(sim, batches=8 if weights == "frozen" else 3)
            rows.append({"weights": weights, "case": label, "free_coordinates": int(sim.reduction["G"].shape[1]),
                         "steps_per_s": round(r, 2)})
            print("constraints_bench: %-7s %-14s %8.1f steps/s" % (weights, label, r), file=sys.stderr)
    summary = {}
    for weights in ("frozen", "dynamic"):
        a = [r for r in rows if r["weights"] == weights]
        summary[weights] = {"speedup_constrained_vs_free": round(a[1]["steps_per_s"] / a[0]["steps_per_s"], 3)}
    result = {"bench": "constraints", "net": "64x64 bicubic", "rows": rows, "summary": summary,
              "load_average": os.getloadavg()}
    os.makedirs(os.path.join(HERE, "results"), exist_ok=True)
    with open(os.path.join(HERE, "results", "constraints_bench.json"), "w") as fh:
        json.dump(result, fh, indent=1)
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
