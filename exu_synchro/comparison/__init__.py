"""Side-by-side comparison of cases: parallel runs, metrics, differences, verdicts, duty cycles.

The public names are imported on first use (PEP 562), so that a module that
needs only the run store (the study engine, say) does not import the engine;
the names are therefore listed here too, and a test keeps the two lists one.
"""

from ..lazy import lazy_exports

__all__ = [
    "Comparison",
    "compare_cases",
    "demo_case_files",
    "report_metric_keys",
    "measure_integrator_spread",
    "DEFAULT_DUTY_CYCLE",
    "SHIPPED_CASES",
]


__getattr__, __dir__ = lazy_exports(__name__, dict.fromkeys(__all__, ".comparison"))
