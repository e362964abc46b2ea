"""The operator namespaces a law is written against, so that one formula serves floats, arrays and compiling.

A law takes an ``ops`` argument and calls ``ops.exp``, ``ops.where`` and the
rest instead of ``math`` or ``numpy``: :data:`SCALAR_OPS` evaluates it on
floats (the per-step path of RADAU5 and of Python force callbacks),
:data:`ARRAY_OPS` on arrays of samples (the energy bookkeeping and the result
series), and the Exudyn adapter hands in the same names built from Exudyn's
symbolic expressions, which it compiles. ``compiled`` tells a law which of
these it is given. (``cam_fem.motion_laws.Operations`` is the same idea for the
groove laws: ``cam_fem`` cannot import this package.)
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

__all__ = ["SCALAR_OPS", "ARRAY_OPS"]


def _scalar_sign(value):
    return math.copysign(1.0, value) if value != 0.0 else 0.0


#: the operations of a law on floats; ``compiled`` tells a law it is evaluated here, not built for compiling
SCALAR_OPS = SimpleNamespace(
    compiled=False,
    exp=math.exp,
    log=math.log,
    tanh=math.tanh,
    abs=abs,
    sign=_scalar_sign,
    where=lambda condition, if_true, if_false: if_true if condition else if_false,
    minimum=min,
    maximum=max,
)
#: ... and on arrays of samples
ARRAY_OPS = SimpleNamespace(
    compiled=False,
    exp=np.exp,
    log=np.log,
    tanh=np.tanh,
    abs=np.abs,
    sign=np.sign,
    where=np.where,
    minimum=np.minimum,
    maximum=np.maximum,
)
