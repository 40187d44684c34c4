# SPDX-License-Identifier: GPL-3.0-or-later
"""The solver facade for features and commands, refusing cleanly when it is not built."""

NOT_BUILT = "DNurbs solver not built: run make"


def require_solver():
    """The facade ``DNurbsWorkbench.solver``; raises its ``SolverNotBuilt`` (an
    ImportError) with "DNurbs solver not built: run make" when the compiled module is
    missing or stale, before anything is created."""
    from .. import solver

    if not solver.available():
        raise solver.SolverNotBuilt(NOT_BUILT)
    return solver
