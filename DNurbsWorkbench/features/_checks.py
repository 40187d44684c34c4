# SPDX-License-Identifier: GPL-3.0-or-later
"""Checking number properties before the geometry sees them, with the property's name.

The geometry functions name their own arguments ("tension: must be finite"); a
designer looks at the property editor, where the number is called ``Tension`` or
``SpringConstant``. So every feature checks its number properties first::

    require_numbers(obj, {"Mass": "> 0", "TensionU": ">= 0", "Offset": "in [0, 1)"})

raises ``ValueError("Morph: Offset must be in [0, 1) (it is 1.5)")``. Every rule
is written so that NaN fails it (comparisons with NaN are false), and infinity
fails all but ">= 0" and "> 0" on their own, hence the extra finiteness test.
"""

import math

RULES = {
    "> 0": lambda x: x > 0,
    ">= 0": lambda x: x >= 0,
    "finite": lambda x: True,
    "finite and not 0": lambda x: x != 0,
    "in [0, 1)": lambda x: 0 <= x < 1,
    "in [0, 1]": lambda x: 0 <= x <= 1,
}


def number_value(obj, name):
    """The property as a float (a length or an angle as its number of mm or degrees)."""
    value = getattr(obj, name)
    return float(getattr(value, "Value", value))


def require_number(obj, name, rule):
    """ValueError "<Label>: <name> must be <rule> (it is <value>)" unless the number
    property ``name`` of ``obj`` is finite and satisfies ``rule`` (a key of RULES)."""
    value = number_value(obj, name)
    if not (math.isfinite(value) and RULES[rule](value)):
        raise ValueError(f"{obj.Label}: {name} must be {rule} (it is {value:g})")
    return value


def require_numbers(obj, rules):
    """require_number for each {name: rule}, in order."""
    for name, rule in rules.items():
        require_number(obj, name, rule)
