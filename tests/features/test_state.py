# SPDX-License-Identifier: GPL-3.0-or-later
"""features/_state.py: proxies survive save and reopen in a real FreeCAD document."""

import unittest

from DNurbsWorkbench.features._state import StateMixin

from tests.support.documents import DocumentTestMixin, saved_python_states


class BareProxy(StateMixin):
    """No instance attributes at all: Python 3.11's own __getstate__ would save null."""

    def __init__(self, obj):
        obj.Proxy = self

    def execute(self, obj):
        pass


class ProxyWithState(StateMixin):
    persistent_attributes = ("mode", "history")
    mode = "default"

    def __init__(self, obj):
        obj.Proxy = self
        self.mode = "tuned"
        self.history = [1, 2.5, {"k": "v"}]
        self.Object = obj  # not JSON: must be left out of the saved state

    def execute(self, obj):
        pass


class TestStateMixin(DocumentTestMixin, unittest.TestCase):

    def test_bare_proxy_is_saved_as_a_dict_not_null(self):
        BareProxy(self.doc.addObject("App::FeaturePython", "Bare"))
        path = self.save_and_reopen()
        state = saved_python_states(path)[("Bare", "Proxy")]
        self.assertEqual(state, {"class": "BareProxy", "state_version": 1})
        self.assertIsInstance(self.doc.getObject("Bare").Proxy, BareProxy)

    def test_declared_attributes_round_trip_and_object_is_left_out(self):
        ProxyWithState(self.doc.addObject("App::FeaturePython", "Stateful"))
        path = self.save_and_reopen()
        saved = saved_python_states(path)[("Stateful", "Proxy")]
        self.assertNotIn("Object", saved)
        proxy = self.doc.getObject("Stateful").Proxy
        self.assertIsInstance(proxy, ProxyWithState)
        self.assertEqual(proxy.mode, "tuned")
        self.assertEqual(proxy.history, [1, 2.5, {"k": "v"}])
        self.assertFalse(hasattr(proxy, "Object"))

    def test_null_or_foreign_state_leaves_class_defaults(self):
        for state in (None, 7, "text", []):
            proxy = ProxyWithState.__new__(ProxyWithState)
            proxy.__setstate__(state)
            self.assertEqual(proxy.mode, "default")
            self.assertFalse(hasattr(proxy, "history"))

    def test_dumps_and_loads_are_the_0_21_names(self):
        proxy = ProxyWithState.__new__(ProxyWithState)
        proxy.mode, proxy.history = "m", []
        state = proxy.dumps()
        self.assertEqual(state, proxy.__getstate__())
        copy = ProxyWithState.__new__(ProxyWithState)
        copy.loads(state)
        self.assertEqual((copy.mode, copy.history), ("m", []))


if __name__ == "__main__":
    unittest.main()
