"""The integrator spread of every verdict metric: the shipped 2->3 laws run with Exudyn and with RADAU5.

    python bench/integrator_spread.py

Runs the five shipped 2->3 motion-law cases (the demo's cases) with both
integrators, computes per verdict metric the largest relative difference
``|a - b| / max(|a|, |b|)`` over the cases
(:func:`exu_synchro.comparison.verdicts.integrator_spread`) and prints it as
the Python table :data:`exu_synchro.comparison.verdicts.MEASURED_INTEGRATOR_SPREAD`
holds (rounded up to two significant digits). The verdicts widen each metric's
tie tolerance by it, so that a difference the integrators do not agree on is
not ranked. About two minutes on 2 cores (RADAU5 takes most of it).
"""

import math


def round_up(value: float) -> float:
    """``value`` rounded up to two significant digits (a tolerance must not shrink by rounding)."""
    if value <= 0.0:
        return 0.0
    exponent = math.floor(math.log10(value)) - 1
    return math.ceil(value / 10.0**exponent) * 10.0**exponent


def main():
    from exu_synchro.comparison import demo_case_files, measure_integrator_spread

    spread = measure_integrator_spread(demo_case_files())
    print("MEASURED_INTEGRATOR_SPREAD = {")
    for key, value in spread.items():
        print(f'    "{key}": {round_up(value):.2g},  # measured {value:.3g}')
    print("}")


if __name__ == "__main__":
    main()
