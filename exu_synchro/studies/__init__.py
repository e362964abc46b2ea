"""Design studies: parameter sweeps, global sensitivity, Monte Carlo and Pareto optimisation on Dask.

A study file (``kind = "study"``, :mod:`exu_synchro.cases.study`) names a base
case, the factors it varies, the design and the outputs. :func:`load_study`
validates it, :meth:`Study.run` runs its points on a Dask cluster (a
LocalCluster by default, any scheduler by address) into a Parquet store that
resumes, and the :class:`StudyResult` carries the table and its analysis.
"""

from .study import Study, StudyResult, load_study

__all__ = ["Study", "StudyResult", "load_study"]
