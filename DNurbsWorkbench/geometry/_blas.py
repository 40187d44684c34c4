# SPDX-License-Identifier: GPL-3.0-or-later
"""One BLAS thread while rounding.

Rounding solves thousands of tiny dense systems (4 x 4 Newton steps, 8 x 8 basis
changes, collocation of a few dozen samples).  Debian's NumPy runs on the
multi-threaded OpenBLAS, which hands even a 60 x 60 solve to its thread pool:
on a busy machine that costs 3 ms instead of 0.05 ms, and it was a fifth of a
rounding call.  ``one_blas_thread()`` sets OpenBLAS to one thread for the
duration and restores the previous count; where OpenBLAS is not the BLAS (or
not on Linux) it does nothing.
"""

import contextlib
import ctypes

_LIBRARY = []           # [ctypes library or None], looked up once


def _openblas():
    if not _LIBRARY:
        found = None
        try:
            with open("/proc/self/maps") as maps:
                paths = sorted({line.split()[-1] for line in maps
                                if "blas" in line and ".so" in line})
        except OSError:
            paths = []
        for path in paths:
            try:
                lib = ctypes.CDLL(path)
            except OSError:
                continue
            if hasattr(lib, "openblas_set_num_threads") and hasattr(lib,
                                                                   "openblas_get_num_threads"):
                found = lib
                break
        _LIBRARY.append(found)
    return _LIBRARY[0]


@contextlib.contextmanager
def one_blas_thread():
    lib = _openblas()
    if lib is None:
        yield
        return
    before = lib.openblas_get_num_threads()
    lib.openblas_set_num_threads(1)
    try:
        yield
    finally:
        lib.openblas_set_num_threads(before)
