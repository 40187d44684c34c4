# SPDX-License-Identifier: GPL-3.0-or-later
"""The registry of the workbench's commands: one entry per command.

To add a command, write its class ``CommandDNurbsXxx`` in its own module under
DNurbsWorkbench/gui/ (most commands subclass ``feature_command.FeatureCommand``),
put its icon in resources/icons/ and add one line to ``COMMANDS``. The workbench's
toolbar and menu, and the GUI tests (icon exists, tooltip not empty, command
registered), all read this list. See docs/commands.md.
"""

import importlib

# (command id, module, class), in toolbar and menu order.
COMMANDS = (
    ("DNurbs_Round", "DNurbsWorkbench.gui.round_command", "CommandDNurbsRound"),
    ("DNurbs_SculptFeature", "DNurbsWorkbench.gui.sculpt_command", "CommandDNurbsSculptFeature"),
    ("DNurbs_Sweep", "DNurbsWorkbench.gui.sweep_command", "CommandDNurbsSweep"),
    ("DNurbs_Swing", "DNurbsWorkbench.gui.swing_command", "CommandDNurbsSwing"),
    ("DNurbs_Fit", "DNurbsWorkbench.gui.fit_command", "CommandDNurbsFit"),
    ("DNurbs_Morph", "DNurbsWorkbench.gui.morph_command", "CommandDNurbsMorph"),
    ("DNurbs_MorphAnimate", "DNurbsWorkbench.gui.morph_animate", "CommandDNurbsMorphAnimate"),
    ("DNurbs_TrimmedPatch", "DNurbsWorkbench.gui.trim_command", "CommandDNurbsTrimmedPatch"),
    ("DNurbs_FFD", "DNurbsWorkbench.gui.ffd_command", "CommandDNurbsFFD"),
    ("DNurbs_Sculpt", "DNurbsWorkbench.gui.sculpt_mode_command", "CommandDNurbsSculpt"),
)


def command_ids():
    """The registered command ids, in toolbar order."""
    return [command_id for command_id, _, _ in COMMANDS]


def command_class(command_id):
    """The class implementing ``command_id``."""
    for known_id, module_name, class_name in COMMANDS:
        if known_id == command_id:
            return getattr(importlib.import_module(module_name), class_name)
    raise KeyError(f"no DNurbs command {command_id!r}")


def register_all():
    """Add every command to FreeCAD (once); return their ids in toolbar order."""
    import FreeCADGui

    known = set(FreeCADGui.listCommands())
    for command_id in command_ids():
        if command_id not in known:
            FreeCADGui.addCommand(command_id, command_class(command_id)())
    return command_ids()
