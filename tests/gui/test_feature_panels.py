# SPDX-License-Identifier: GPL-3.0-or-later
"""Every feature's task panel and view provider in the FreeCAD window
(tests/support/gui.PanelContractMixin): Cancel undoes an edit, OK with a bad input
says why and stays open, the view provider survives save and reopen. The features are made as in
tests/features/test_feature_contracts.py."""

import math
import unittest

from tests.features import test_feature_contracts as contracts
from tests.support.gui import PanelContractMixin


def panel_test(contract, panel_bad_input=None):
    """The panel test class of the feature contract class ``contract``; ``panel_bad_input``
    where the first of its bad inputs is a value the panel's form writes back."""
    return type(contract.__name__.replace("Contract", "Panel"),
                (PanelContractMixin, unittest.TestCase),
                {"make": contract.make, "edit": contract.edit, "bad_inputs": contract.bad_inputs,
                 "panel_bad_input": panel_bad_input, "__module__": __name__})


TestRoundPanel = panel_test(contracts.TestRoundContract, ("Tension", math.nan, "tension"))
TestSculptPanel = panel_test(contracts.TestSculptContract)
TestFitPanel = panel_test(contracts.TestFitContract, ("Margin", math.nan, "Margin"))
TestMorphPanel = panel_test(contracts.TestMorphContract)
TestTrimmedPatchPanel = panel_test(contracts.TestTrimmedPatchContract, ("Mass", math.nan, "Mass"))
TestFFDPanel = panel_test(contracts.TestFFDContract)
TestSweepPanel = panel_test(contracts.TestSweepContract)
TestSwingPanel = panel_test(contracts.TestSwingContract)


if __name__ == "__main__":
    unittest.main()
