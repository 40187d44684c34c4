# SPDX-License-Identifier: GPL-3.0-or-later
"""round_edges on the corpus of separate edges and tangent chains (issue 5):
validity, continuity measured by the independent checker at every new seam,
removed volume against OCCT's fillet, STEP export (corpus_checks.py)."""

import unittest

from tests.geometry import corpus
from tests.geometry.corpus_checks import CorpusChecks


class RoundingCorpus(CorpusChecks, unittest.TestCase):
    continuity = "G2"
    case_source = staticmethod(corpus.cases)


class RoundingCorpusG1(RoundingCorpus):
    continuity = "G1"


if __name__ == "__main__":
    unittest.main()
