#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""D-NURBS rounding (G1 and G2) against OpenCASCADE's makeFillet on the rounding corpus.

    /usr/bin/python3 bench/round_vs_occt.py [CASE ...] [--repeat N]

The corpus has two groups: ``edges`` (separate edges and tangent chains, issue 5)
and ``vertex`` (edges meeting at vertices: corner patches, miters, mixed
vertices, apexes of four or more faces, issue 6; for equal radii at a box corner
OCCT builds an exact sphere patch, G1 only; D-NURBS rounds skewed corners and
apexes in G2 on blends with flat ends, flat_ends.py).  With CASE names only those
are run, and their rows replace the stored ones in the results (the summaries are
made again from all rows).

Every (case, method) runs in its own subprocess (OpenCASCADE can crash), timed
inside it around the rounding call only (best of N repeats, after a warm-up on
a small box).  Each result is measured with the independent seam checker
(DNurbsWorkbench.geometry.continuity) on the faces the operation created.
``r_dk`` is the worst radius x curvature jump where a new face meets an old one
or another new face (corner patches included); ``r_dk_joint`` where two pieces of
one tangent chain's blend meet (G1 only: the chain's faces themselves jump in
curvature there).
Prints the JSON and writes bench/results/round_vs_occt.{json,md}.
"""

import json
import os
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
METHODS = ("occt", "dnurbs_G1", "dnurbs_G2")
TIMEOUT_S = 300


def _setup_paths():
    # this checkout first, before FreeCAD puts its Mod folders on the path;
    # tests.geometry then imports FreeCAD (from /usr/lib/freecad/lib if needed)
    sys.path.insert(0, ROOT)
    import tests.geometry  # noqa: F401


def _operate(method, case):
    from DNurbsWorkbench.geometry import round_edges
    if method == "occt":
        edges = [case.shape.getElement(name) for name in case.edges]
        return case.shape.makeFillet(case.radius, edges)
    return round_edges(case.shape, case.edges, case.radius, method.split("_")[1],
                       **case.options)


def worker(case_name, method, repeat):
    _setup_paths()
    import Part
    from tests.geometry.corpus import new_faces
    from tests.geometry.corpus_checks import chain_joint
    from DNurbsWorkbench.geometry.continuity import shape_seams
    case = {c.name: c for c in all_cases()}[case_name]
    warm = Part.makeBox(10, 10, 10)
    try:
        if method == "occt":
            warm.makeFillet(1.0, [warm.Edges[0]])
        else:
            from DNurbsWorkbench.geometry import round_edges
            round_edges(warm, ["Edge1"], 1.0, method.split("_")[1])
    except Exception:
        pass
    out = {"case": case_name, "method": method, "kind": case.kind, "radius": case.radius,
           "group": case.group}
    times = []
    try:
        for _ in range(repeat):
            start = time.perf_counter()
            result = _operate(method, case)
            times.append(time.perf_counter() - start)
    except Exception as exc:                      # a failure is a result here
        out.update(success=False, error="%s: %s" % (type(exc).__name__, exc))
        return out
    out["time"] = min(times)
    out["success"] = True
    solids = result.Solids
    out["valid"] = bool(result.isValid() and len(solids) == 1 and len(result.Shells) == 1
                        and result.Shells[0].isClosed())
    out["volume"] = result.Volume
    out["removed_volume"] = case.shape.Volume - result.Volume
    new = new_faces(case.shape, result)
    seams = [s for s in shape_seams(result, new, samples=64, radius=case.radius) if s["smooth"]]
    contact = [s for s in seams if not chain_joint(result, s)]
    joints = [s for s in seams if chain_joint(result, s)]
    out["new_faces"] = len(new)
    out["seams"] = len(seams)
    if seams:
        out["gap"] = max(s["gap"] for s in seams)
        out["angle"] = max(s["angle"] for s in seams)
    if contact:
        out["r_dk"] = max(s["r_dk"] for s in contact)
    if joints:
        out["r_dk_joint"] = max(s["r_dk"] for s in joints)
    try:
        path = os.path.join(ROOT, "bench", "results", "tmp_%s_%s.step" % (case_name, method))
        result.exportStep(path)
        out["step"] = os.path.getsize(path) > 0
        os.remove(path)
    except Exception as exc:
        out["step"] = False
        out["step_error"] = str(exc)
    return out


def all_cases():
    """Both groups of the corpus; each case gets ``group`` ("edges" or "vertex")."""
    from tests.geometry.corpus import (apex_cases, cases, skew_solid_cases, skewed_curved_cases,
                                       vertex_cases)
    out = []
    for group, source in (("edges", cases), ("vertex", lambda: vertex_cases() + apex_cases() +
                                             skewed_curved_cases() + skew_solid_cases())):
        for case in source():
            case.group = group
            out.append(case)
    return out


def _run(case_name, method, repeat):
    cmd = [sys.executable, os.path.abspath(__file__), "--worker", case_name, method,
           "--repeat", str(repeat)]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        return {"case": case_name, "method": method, "success": False, "error": "timeout"}
    for line in reversed(proc.stdout.splitlines()):
        if line.startswith("{"):
            return json.loads(line)
    return {"case": case_name, "method": method, "success": False,
            "error": "crashed (exit %d): %s" % (proc.returncode, proc.stderr.strip()[-300:])}


def _fmt(value, spec):
    return "" if value is None else format(value, spec)


def markdown(rows):
    lines = ["| case | method | ok | valid | gap mm | angle deg | r*dk | r*dk joints | removed mm^3 "
             "| time s | x OCCT |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    occt = {r["case"]: r.get("time") for r in rows if r["method"] == "occt"}
    for r in rows:
        ratio = None
        if r.get("time") and occt.get(r["case"]):
            ratio = r["time"] / occt[r["case"]]
        lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["case"], r["method"], "yes" if r.get("success") else "NO: " + r.get("error", "")[:60],
            {True: "yes", False: "NO"}.get(r.get("valid"), ""), _fmt(r.get("gap"), ".1e"),
            _fmt(r.get("angle"), ".1e"), _fmt(r.get("r_dk"), ".3g"), _fmt(r.get("r_dk_joint"), ".3g"),
            _fmt(r.get("removed_volume"), ".3f"), _fmt(r.get("time"), ".4f"), _fmt(ratio, ".1f")))
    return "\n".join(lines)


def summary(rows, group=None):
    out = {}
    occt = {r["case"]: r for r in rows if r["method"] == "occt"}
    for method in METHODS:
        mine = [r for r in rows if r["method"] == method and group in (None, r.get("group"))]
        ok = [r for r in mine if r.get("success") and r.get("valid")]
        ratios = [r["time"] / occt[r["case"]]["time"] for r in ok
                  if occt.get(r["case"], {}).get("time")]
        out[method] = {
            "cases": len(mine), "valid": len(ok),
            "median_time": statistics.median([r["time"] for r in ok]) if ok else None,
            "median_time_ratio_vs_occt": statistics.median(ratios) if ratios else None,
            "max_r_dk": max((r.get("r_dk") or 0.0) for r in ok) if ok else None,
        }
    return out


def _merged(path, rows, order):
    """The stored rows with those of the cases in ``rows`` replaced, in corpus order."""
    with open(path) as f:
        stored = json.load(f)["rows"]
    fresh = {r["case"] for r in rows}
    merged = [r for r in stored if r["case"] not in fresh] + rows
    rank = {name: k for k, name in enumerate(order)}
    return sorted(merged, key=lambda r: (rank.get(r["case"], len(rank)),
                                         METHODS.index(r["method"])))


def main(argv):
    if argv[:1] == ["--worker"]:
        repeat = int(argv[argv.index("--repeat") + 1]) if "--repeat" in argv else 3
        print(json.dumps(worker(argv[1], argv[2], repeat)))
        return 0
    repeat = 3
    if "--repeat" in argv:
        i = argv.index("--repeat")
        repeat = int(argv[i + 1])
        argv = argv[:i] + argv[i + 2:]
    _setup_paths()
    names = argv or [c.name for c in all_cases()]
    rows = []
    for name in names:
        for method in METHODS:
            row = _run(name, method, repeat)
            rows.append(row)
            print("%-16s %-10s %s" % (name, method, "ok" if row.get("success") else
                                      row.get("error", "")[:80]), file=sys.stderr)
    path = os.path.join(ROOT, "bench", "results", "round_vs_occt.json")
    if argv and os.path.exists(path):
        rows = _merged(path, rows, [c.name for c in all_cases()])
    result = {"bench": "round_vs_occt", "rows": rows, "summary": summary(rows),
              "summary_by_group": {g: summary(rows, g) for g in ("edges", "vertex")}}
    os.makedirs(os.path.join(ROOT, "bench", "results"), exist_ok=True)
    with open(path, "w") as f:
        json.dump(result, f, indent=1)
    with open(os.path.join(ROOT, "bench", "results", "round_vs_occt.md"), "w") as f:
        f.write(markdown(rows) + "\n\n```\n" + json.dumps(
            {"all": result["summary"], **result["summary_by_group"]}, indent=1) + "\n```\n")
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
