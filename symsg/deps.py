"""Imports of third-party modules that need care.

dd imports networkx when it is installed (dd's metadata requires it), only for graph
exports that symsg never uses, and networkx's import is most of symsg's start-up time.
:func:`import_dd` imports a module of dd with networkx hidden, unless networkx or dd's
helpers are already loaded, and then un-hides it: a program that imports networkx
afterwards gets it as usual, and only dd's own networkx exports are unavailable.
"""

from __future__ import annotations

import importlib
import sys
from types import ModuleType


def import_dd(name: str = "dd") -> ModuleType:
    """``importlib.import_module(name)`` for a module of the dd package (``dd.cudd``,
    ``dd.autoref``), without importing networkx."""
    if "dd._utils" in sys.modules or "networkx" in sys.modules:
        return importlib.import_module(name)
    sys.modules["networkx"] = None          # type: ignore[assignment]  # import fails: dd skips it
    try:
        return importlib.import_module(name)
    finally:
        if "networkx" in sys.modules and sys.modules["networkx"] is None:
            del sys.modules["networkx"]
