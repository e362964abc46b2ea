"""Force laws written against an operator namespace, recorded as Exudyn symbolic expressions.

The Exudyn adapter hands in Exudyn's ``symbolic`` module (it alone imports
Exudyn); this module builds from it the namespace a law is written against
(:data:`~exu_synchro.models.guide_contacts.GuideMotion`,
:class:`~exu_synchro.models.phases.CompiledForce`,
:class:`~exu_synchro.models.compiled_laws.PairLaw`) and records a phase's
:class:`~exu_synchro.models.compiled_laws.PhaseLaws` as one vector expression
of the body coordinates, which Exudyn evaluates in C++.
"""

from __future__ import annotations

from types import SimpleNamespace

__all__ = ["symbolic_operations", "record_phase_laws"]


def symbolic_operations(symbolic) -> SimpleNamespace:
    """The operator namespace of the laws (``sin``, ``where``, ``tanh``, ...) as ``symbolic`` expressions.

    ``real(value)`` turns a float into an expression (an expression stays as it is).
    """

    def real(value):
        return value if isinstance(value, symbolic.Real) else symbolic.Real(float(value))

    return SimpleNamespace(
        compiled=True,
        real=real,
        sin=symbolic.sin,
        cos=symbolic.cos,
        where=lambda condition, if_true, if_false: symbolic.IfThenElse(condition, real(if_true), real(if_false)),
        minimum=lambda a, b: symbolic.min(real(a), real(b)),
        maximum=lambda a, b: symbolic.max(real(a), real(b)),
        exp=symbolic.exp,
        log=symbolic.log,
        tanh=symbolic.tanh,
        abs=symbolic.abs,
        sign=symbolic.sign,
    )


def record_phase_laws(symbolic, ops, laws, size: int, mbs, interface) -> dict:
    """Record the generalized force of ``laws`` (a PhaseLaws) on ``size`` coordinates as a symbolic vector.

    ``interface`` is Exudyn's description of the body's force function
    (argument types, names and return type). Exudyn's own converter records a
    vector argument with length zero, so the vectors are made here with the
    body's length. Returns the record from which Exudyn makes the function.
    """
    argument_types, argument_names, (return_type, *_) = interface[:3]
    recording = symbolic.GetRecording()
    symbolic.SetRecording(True)
    try:
        t_name, item_name, q_name, v_name = argument_names[1:]
        t, item = symbolic.Real(t_name, 0.0), symbolic.Real(item_name, 0)
        q, v = symbolic.Vector(q_name, [0.0] * size), symbolic.Vector(v_name, [0.0] * size)
        total = [symbolic.Real(0.0) for _ in range(size)]
        for law in laws.pair_laws:
            d = [q[i] if j is None else q[i] - q[j] for i, j in law.pairs]
            d_dot = [v[i] if j is None else v[i] - v[j] for i, j in law.pairs]
            for (i, j), force in zip(law.pairs, law.law(t, d, d_dot, ops)):
                total[i] = total[i] + force
                if j is not None:
                    total[j] = total[j] - force
        return {
            "functionName": "phase_laws",
            "argList": [mbs, t, item, q, v],
            "argTypeList": argument_types,
            "returnValue": symbolic.Vector(total),
            "returnType": return_type,
        }
    finally:
        symbolic.SetRecording(recording)
