# SPDX-License-Identifier: GPL-3.0-or-later
"""The workbench's GUI: commands, task panels and view providers.

Imported only when FreeCAD's GUI is up (``FreeCAD.GuiUp``). Adding a command:
docs/commands.md.
"""
