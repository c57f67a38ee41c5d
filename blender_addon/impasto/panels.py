"""Drawing shared by the feature packages' panels: the core module's status, and a list beside
its column of buttons."""
import textwrap
from typing import NamedTuple

import bpy

from . import core_module


def draw_core_status(layout):
    """A clear error box when the core module cannot be used, wrapped to the region's width."""
    if core_module.import_error is not None:
        box = layout.box()
        box.alert = True
        region = bpy.context.region
        # About 7 pixels a character at UI scale 1, less the box's margins and icon.
        pixels = (region.width if region is not None else 400) - 60
        columns = max(16, int(pixels / (7.0 * bpy.context.preferences.system.ui_scale)))
        for number, line in enumerate(textwrap.wrap(core_module.import_error, columns)):
            box.label(text=line, icon='ERROR' if number == 0 else 'BLANK1')


class Button(NamedTuple):
    """An icon button beside a list: operator `idname` with `properties` set, or with `menu`, a
    menu of the values of the operator's enum property of that name."""
    idname: str
    icon: str
    properties: dict = None
    menu: str = ""


def draw_list(layout, list_type, data, collection, active_index, buttons, rows=3):
    """A UIList of `data`.`collection` (a `list_type` UIList, the active item at
    `data`.`active_index`) beside a column of Buttons, top to bottom (None leaves a gap): the
    layout of every impasto list."""
    row = layout.row()
    row.template_list(list_type, "", data, collection, data, active_index, rows=rows)
    column = row.column(align=True)
    for button in buttons:
        if button is None:
            column.separator()
        elif button.menu:
            column.operator_menu_enum(button.idname, button.menu, icon=button.icon, text="")
        else:
            operator = column.operator(button.idname, icon=button.icon, text="")
            for name, value in (button.properties or {}).items():
                setattr(operator, name, value)
