"""Test functions of sensitivity analysis with known answers, evaluated through the study engine to check it.

Ishigami function (Ishigami and Homma, "An importance quantification
technique in uncertainty analysis for computer models", 1990), with
``x_i`` uniform on ``[-pi, pi]``::

    f(x) = sin(x1) + a sin(x2)^2 + b x3^4 sin(x1)

Its variance decomposition is known in closed form (Sobol' and Levitan,
1999; the values of SALib's and UQLab's documentation):

    V   = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2
    V1  = (1 + b pi^4/5)^2 / 2,   V2 = a^2/8,   V3 = 0
    V13 = b^2 pi^8 (1/18 - 1/50)
    S_i = V_i / V,  ST1 = (V1 + V13)/V,  ST2 = S2,  ST3 = V13/V

With a = 7, b = 0.1: S = (0.3139, 0.4424, 0), ST = (0.5576, 0.4424, 0.2437).
"""

from __future__ import annotations

import math

__all__ = ["FUNCTIONS", "ishigami", "ishigami_indices"]

ISHIGAMI_A, ISHIGAMI_B = 7.0, 0.1


def ishigami(inputs: dict) -> dict:
    """The Ishigami function of ``x1, x2, x3`` (a = 7, b = 0.1) as the output ``y``."""
    x1, x2, x3 = inputs["x1"], inputs["x2"], inputs["x3"]
    return {"y": math.sin(x1) + ISHIGAMI_A * math.sin(x2) ** 2 + ISHIGAMI_B * x3**4 * math.sin(x1)}


def ishigami_indices(a: float = ISHIGAMI_A, b: float = ISHIGAMI_B) -> tuple[list[float], list[float]]:
    """The exact first-order and total Sobol indices ``(S, ST)`` of the Ishigami function."""
    pi4, pi8 = math.pi**4, math.pi**8
    v1 = 0.5 * (1.0 + b * pi4 / 5.0) ** 2
    v2 = a * a / 8.0
    v13 = b * b * pi8 * (1.0 / 18.0 - 1.0 / 50.0)
    total = v1 + v2 + v13
    return [v1 / total, v2 / total, 0.0], [(v1 + v13) / total, v2 / total, v13 / total]


#: test function name (as a study file's ``function``) -> function of the inputs' dictionary
FUNCTIONS = {"ishigami": ishigami}
