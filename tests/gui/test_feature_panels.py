# SPDX-License-Identifier: GPL-3.0-or-later
"""Every feature's task panel and view provider in the FreeCAD window
(tests/support/gui.PanelContractMixin): Cancel undoes an edit, the view provider
survives save and reopen. The features are made as in
tests/features/test_feature_contracts.py."""

import unittest

from tests.features import test_feature_contracts as contracts
from tests.support.gui import PanelContractMixin


def panel_test(contract):
    """The panel test class of the feature contract class ``contract``."""
    return type(contract.__name__.replace("Contract", "Panel"),
                (PanelContractMixin, unittest.TestCase),
                {"make": contract.make, "edit": contract.edit, "__module__": __name__})


TestRoundPanel = panel_test(contracts.TestRoundContract)
TestSculptPanel = panel_test(contracts.TestSculptContract)
TestFitPanel = panel_test(contracts.TestFitContract)
TestMorphPanel = panel_test(contracts.TestMorphContract)
TestTrimmedPatchPanel = panel_test(contracts.TestTrimmedPatchContract)
TestFFDPanel = panel_test(contracts.TestFFDContract)
TestSweepPanel = panel_test(contracts.TestSweepContract)
TestSwingPanel = panel_test(contracts.TestSwingContract)


if __name__ == "__main__":
    unittest.main()
