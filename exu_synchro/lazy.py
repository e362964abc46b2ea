"""Names imported on first use (PEP 562), so that work that needs little does not pay for everything.

``import exu_synchro`` and the command line's input checks must not pay for
Exudyn, scipy and matplotlib, and a run of one kind must not import the models
of every other kind. Two forms:

* :class:`LazyRegistry`: a table ``key -> "module:name"`` (the case schemas,
  the model builders and result functions by case kind) whose keys are known
  at once and whose objects are imported when first looked up;
* :func:`lazy_exports`: the ``__getattr__`` and ``__dir__`` of a package whose
  public names are imported when first read::

      __getattr__, __dir__ = lazy_exports(__name__, {"load_case": ".loader"})
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping

__all__ = ["LazyRegistry", "lazy_exports"]


class LazyRegistry(Mapping):
    """A registry ``key -> object`` whose objects are imported on first use: ``{key: "module:name"}``.

    The keys are known at once (membership, iteration, the error message that
    lists them); ``registry[key]`` imports ``module`` (relative to ``package``)
    the first time, so validating a case imports the schema of its own kind only.

    Parameters
    ----------
    package : str
        The package the module paths are relative to (``__package__``).
    paths : dict of str -> str
        ``key -> "module:name"``, e.g. ``{"gearshift": "gearshift:GearshiftCase"}``.
    """

    def __init__(self, package: str, paths: dict[str, str]):
        self._package, self._paths, self._loaded = package, dict(paths), {}

    def __getitem__(self, key: str):
        if key not in self._loaded:
            module, _, name = self._paths[key].partition(":")
            self._loaded[key] = getattr(importlib.import_module(f".{module}", self._package), name)
        return self._loaded[key]

    def __iter__(self):
        return iter(self._paths)

    def __len__(self) -> int:
        return len(self._paths)


def lazy_exports(package: str, exports: Mapping[str, str]) -> tuple[Callable, Callable]:
    """The module ``__getattr__`` and ``__dir__`` of ``package`` for ``exports`` (name -> relative module)."""
    namespace = vars(sys.modules[package])
    registry = LazyRegistry(package, {name: f"{module[1:]}:{name}" for name, module in exports.items()})

    def __getattr__(name: str):
        if name not in registry:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        namespace[name] = registry[name]  # found directly from now on
        return namespace[name]

    def __dir__():
        return sorted(set(namespace) | set(exports))

    return __getattr__, __dir__
