# SPDX-License-Identifier: GPL-3.0-or-later
"""one_blas_thread: one OpenBLAS thread inside, the previous count restored after
(also when the body raises)."""

import unittest

import numpy as np

from DNurbsWorkbench.geometry._blas import _openblas, one_blas_thread


class TestOneBlasThread(unittest.TestCase):
    def test_restores_the_thread_count(self):
        np.linalg.solve(np.eye(3), np.ones(3))          # BLAS loaded
        lib = _openblas()
        if lib is None:
            self.skipTest("NumPy does not run on OpenBLAS here")
        before = lib.openblas_get_num_threads()
        with one_blas_thread():
            self.assertEqual(lib.openblas_get_num_threads(), 1)
        self.assertEqual(lib.openblas_get_num_threads(), before)
        with self.assertRaises(ZeroDivisionError):
            with one_blas_thread():
                1 / 0
        self.assertEqual(lib.openblas_get_num_threads(), before)


if __name__ == "__main__":
    unittest.main()
