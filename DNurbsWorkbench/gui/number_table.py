# SPDX-License-Identifier: GPL-3.0-or-later
"""Tables of numbers in task panels (the springs of the sculpt, sweep and FFD panels).

Cells hold ``repr(float)`` text, so a value shown and read back is the same float;
reading names the first cell that is not a number ("spring 2: target x 'ab' is not
a number"), which the panel shows instead of writing anything.
"""

from PySide2 import QtWidgets


def add_table_with_buttons(layout, table, on_add, on_remove, add_text="Add spring"):
    """Put ``table`` in ``layout`` with an add and a remove button under it."""
    buttons = QtWidgets.QHBoxLayout()
    add, remove = QtWidgets.QPushButton(add_text), QtWidgets.QPushButton("Remove")
    add.clicked.connect(on_add)
    remove.clicked.connect(on_remove)
    buttons.addWidget(add)
    buttons.addWidget(remove)
    layout.addWidget(table)
    layout.addLayout(buttons)


def append_row(table, values, start=0):
    """Add a row holding ``values`` (numbers) from column ``start`` on; its index."""
    row = table.rowCount()
    table.insertRow(row)
    for column, value in enumerate(values, start=start):
        table.setItem(row, column, QtWidgets.QTableWidgetItem(repr(float(value))))
    return row


def read_rows(table, titles, start=0, what="spring"):
    """[[float]] of the columns ``start`` .. ``len(titles) - 1`` of every row; ValueError
    names the row (``what`` k) and the column title of a cell that is not a number."""
    rows = []
    for row in range(table.rowCount()):
        values = []
        for column in range(start, len(titles)):
            item = table.item(row, column)
            text = item.text() if item is not None else ""
            try:
                values.append(float(text))
            except ValueError:
                raise ValueError(f"{what} {row + 1}: {titles[column]} {text!r} is not a "
                                 "number") from None
        rows.append(values)
    return rows


def remove_selected_rows(table):
    """Remove every row with a selected cell."""
    for row in sorted({index.row() for index in table.selectedIndexes()}, reverse=True):
        table.removeRow(row)
