"""Packages whose public names are imported on first use (PEP 562).

``import exu_synchro`` and the command line's input checks must not pay for
Exudyn, scipy and matplotlib, so a package lists its public names with the
module that defines each and imports that module when a name is first read::

    __getattr__, __dir__ = lazy_exports(__name__, {"load_case": ".loader"})

The value read is then bound in the package, so later reads are plain
attribute look-ups.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping

__all__ = ["lazy_exports"]


def lazy_exports(package: str, exports: Mapping[str, str]) -> tuple[Callable, Callable]:
    """The module ``__getattr__`` and ``__dir__`` of ``package`` for ``exports`` (name -> relative module)."""
    namespace = vars(sys.modules[package])

    def __getattr__(name: str):
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(exports[name], package), name)
        namespace[name] = value
        return value

    def __dir__():
        return sorted(set(namespace) | set(exports))

    return __getattr__, __dir__
