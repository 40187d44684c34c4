# SPDX-License-Identifier: GPL-3.0-or-later
"""Solver speed: implicit steps per second against the net size (issue 3).

For bicubic nets from 16² to 128², frozen and dynamic weights, 1 and 2
threads: steps per second, conjugate-gradient iterations per step. The peer,
measured in the same run, is the same implicit step (eq. 29, frozen weights)
with the matrices assembled by ``dn.solver.matrices`` and scipy's sparse
matrix products and conjugate gradients (same tolerance and cap).

Two regimes: "sheet" has its control points one unit apart (a 100 mm panel
with unit densities in mm: the mass term dominates at dt = 0.01, the regime
the paper's "2 CG iterations" describe); "unit square" squeezes the same net
into [0, 1]², where stiffness dominates and CG needs its full cap.

Each case (and the peer) is measured in R fresh runs (``--repeat R``, default 3) and the best
run counts, as timeit does: on this virtual machine the same step's speed drifts by 10-20 %
over seconds, with nothing else running. Every run's rate is kept in the JSON ("rates").

Prints one JSON document; writes bench/results/solver_bench.json and .png.
Targets (2 cores): dynamic 32² >= 60 steps/s, 64² >= 15; frozen 100² >= 200.
"""

import json
import os
import statistics
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

import DNurbsWorkbench.solver as S  # noqa: E402

DT = 0.01
CG = (10, 1e-3)


def net(n, spacing, deg=3):
    knots = [0.0] * (deg + 1) + list(np.linspace(0, 1, n - deg + 1)[1:-1]) + [1.0] * (deg + 1)
    g = np.array([sum(knots[i + 1:i + deg + 1]) / deg for i in range(n)])
    X, Y = np.meshgrid(g * spacing * (n - 1), g * spacing * (n - 1), indexing="ij")
    P = np.stack([X, Y, 0.05 * spacing * (n - 1) * np.sin(3 * g)[:, None] * np.cos(2 * g)[None, :]], -1)
    return S.Surface(P, np.ones((n, n)), knots, knots, deg, deg)


def simulation(n, spacing, weights, threads, quadrature=None):
    s = net(n, spacing)
    corners = [0, n - 1, n * (n - 1), n * n - 1]
    sim = S.Simulation(s, S.Material(), S.Constraints(s).fix(corners), dt=DT, weights=weights,
                       threads=threads, cg_iterations=CG[0], cg_tolerance=CG[1], quadrature=quadrature)
    size = spacing * (n - 1)
    h = sim.add_spring(0.5, 0.5, [0.5 * size, 0.5 * size, 0.3 * size], 10.0)
    return sim, h, size


def time_steps(sim, h, size, budget):
    """Median steps per second over a few batches; the spring target moves."""
    sim.step(2)
    rates, its = [], []
    deadline = time.time() + budget
    k = 0
    while time.time() < deadline or len(rates) < 3:
        batch = 5
        t = time.perf_counter()
        r = sim.step(batch)
        rates.append(batch / (time.perf_counter() - t))
        its.append(r["cg_iterations"] / batch)
        k += 1
        sim.move_spring(h, target=[0.5 * size, (0.5 + 0.1 * np.sin(k)) * size, 0.3 * size])
        if len(rates) >= 40:
            break
    return statistics.median(rates), statistics.mean(its)


def scipy_peer(n, spacing, budget):
    """The frozen implicit step with assembled matrices and scipy's CG."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spl
    s = net(n, spacing)
    M, D, K = S.matrices(s, S.Material(), weights="frozen")
    free = np.array([i for i in range(4 * n * n) if i % 4 != 3 and i // 4 not in (0, n - 1, n * (n - 1), n * n - 1)])
    A = (4 * M + 2 * DT * D + 4 * DT * DT * K).tocsr()[free][:, free]
    Mf, Df = M.tocsr()[free][:, free], D.tocsr()[free][:, free]
    Pinv = sp.diags(1.0 / A.diagonal())
    p = s.p[free]
    pm = p.copy()
    f = np.zeros(p.size)
    rates = []
    deadline = time.time() + budget
    while time.time() < deadline or len(rates) < 3:
        t = time.perf_counter()
        for _ in range(5):
            r = 8 * (Mf @ p) - 4 * (Mf @ pm) + 2 * DT * (Df @ pm) + f
            x, _info = spl.cg(A, r, x0=2 * p - pm, tol=CG[1], maxiter=CG[0], M=Pinv)
            pm, p = p, x
        rates.append(5 / (time.perf_counter() - t))
        if len(rates) >= 40:
            break
    return statistics.median(rates)


def repeat_count(argv):
    if "--repeat" in argv:
        i = argv.index("--repeat")
        if i + 1 >= len(argv) or not argv[i + 1].isdigit() or int(argv[i + 1]) < 1:
            raise SystemExit("solver_bench: --repeat needs a positive whole number")
        return int(argv[i + 1])
    return 3


def main():
    quick = "--quick" in sys.argv
    repeat = repeat_count(sys.argv)
    rows = []
    cases = []
    for regime, spacing in (("sheet", 1.0), ("unit square", None)):
        for n in (16, 32, 64, 100, 128):
            for weights in ("frozen", "dynamic"):
                if weights == "dynamic" and n > 64:
                    continue
                for threads in (1, 2):
                    cases.append((regime, spacing, n, weights, threads, None))
    # Dynamic weights also with the paper's lowest rule, 4 Gauss points per
    # direction (the default is degree + 2 = 5 for bicubics).
    for n in (32, 64):
        cases.append(("sheet", 1.0, n, "dynamic", 2, 4))
    for regime, spacing, n, weights, threads, quadrature in cases:
        if quick and n > 64:
            continue
        sp_ = spacing if spacing else 1.0 / (n - 1)
        runs = []
        for _ in range(repeat):
            sim, h, size = simulation(n, sp_, weights, threads, quadrature)
            runs.append(time_steps(sim, h, size, budget=1.5 if n < 64 else 3.0))
        rate, its = max(runs)
        rows.append({"regime": regime, "n": n, "weights": weights, "threads": threads,
                     "gauss_points": quadrature or 5, "steps_per_s": round(rate, 2),
                     "rates": [round(r, 2) for r, _ in runs], "cg_iterations_per_step": round(its, 2)})
        print("solver_bench: %-11s %3d^2 %-7s %d thread(s) %d Gauss: %8.1f steps/s, %.1f CG its/step"
              % (regime, n, weights, threads, quadrature or 5, rate, its), file=sys.stderr)
    peers = []
    for regime, spacing in (("sheet", 1.0), ("unit square", None)):
        for n in (32, 64, 100):
            sp_ = spacing if spacing else 1.0 / (n - 1)
            rates = [scipy_peer(n, sp_, budget=2.0) for _ in range(repeat)]
            rate = max(rates)
            peers.append({"regime": regime, "n": n, "weights": "frozen", "peer": "scipy assembled + cg",
                          "steps_per_s": round(rate, 2), "rates": [round(r, 2) for r in rates]})
            print("solver_bench: peer %-11s %3d^2: %8.1f steps/s" % (regime, n, rate), file=sys.stderr)

    def rate_of(regime, n, weights, gauss=5, threads=2):
        best = [r["steps_per_s"] for r in rows if r["regime"] == regime and r["n"] == n and
                r["weights"] == weights and r["threads"] <= threads and r["gauss_points"] == gauss]
        return max(best) if best else None

    targets = [
        {"case": "dynamic 32^2 sheet", "target": 60, "measured": rate_of("sheet", 32, "dynamic")},
        {"case": "dynamic 32^2 sheet, 4 Gauss points", "target": 60,
         "measured": rate_of("sheet", 32, "dynamic", 4)},
        {"case": "dynamic 64^2 sheet", "target": 15, "measured": rate_of("sheet", 64, "dynamic")},
        {"case": "dynamic 64^2 sheet, 4 Gauss points", "target": 15,
         "measured": rate_of("sheet", 64, "dynamic", 4)},
        {"case": "frozen 100^2 sheet", "target": 200, "measured": rate_of("sheet", 100, "frozen")},
    ]
    for t in targets:
        t["met"] = t["measured"] is not None and t["measured"] >= t["target"]
    result = {"bench": "solver", "dt": DT, "cg": {"max_iterations": CG[0], "tolerance": CG[1]}, "repeat": repeat,
              "cpu_count": os.cpu_count(), "load_average": os.getloadavg(), "rows": rows, "peers": peers,
              "targets": targets}
    out_dir = os.path.join(HERE, "results")
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "solver_bench.json"), "w") as fh:
        json.dump(result, fh, indent=1)
    plot(rows, peers, os.path.join(out_dir, "solver_bench.png"))
    print(json.dumps(result, indent=1))


def plot(rows, peers, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, regime in zip(axes, ("sheet", "unit square")):
        for weights in ("frozen", "dynamic"):
            for threads, style in ((1, "--"), (2, "-")):
                pts = [(r["n"], 1000.0 / r["steps_per_s"]) for r in rows
                       if r["regime"] == regime and r["weights"] == weights and r["threads"] == threads
                       and r["gauss_points"] == 5]
                if pts:
                    ax.plot(*zip(*pts), style, marker="o", label="%s, %d thread%s" % (weights, threads,
                                                                                     "s" if threads > 1 else ""))
        pp = [(r["n"], 1000.0 / r["steps_per_s"]) for r in peers if r["regime"] == regime]
        if pp:
            ax.plot(*zip(*pp), ":", marker="s", color="k", label="scipy peer (frozen)")
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.set_title("%s (dt = %g)" % (regime, DT))
        ax.set_xlabel("control points per side (bicubic)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("ms per implicit step")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    main()
