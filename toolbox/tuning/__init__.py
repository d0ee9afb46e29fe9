r"""Parameter optimisation of DMPs: the Bayesian search of (alpha_z, nfs) (paper Sec. II-B).

For one dimension of a demonstration, :func:`optimize_fit` (:func:`optimize` of its
:class:`toolbox.dmp.FitObjective`) minimises the paper's cost (Eq. 9-12)

.. math::

    \varepsilon(\alpha_z, n_{fs}) = k_1 \varepsilon_p + k_2 \varepsilon_v + k_3 \varepsilon_a

of the DMP refit at each candidate over ``alpha_z`` in [0.01, 50] (continuous, searched in log
scale) and ``nfs`` in [2, 200] (integer), the paper's bounds. Modules, one concept each:

* :mod:`.space`: bounds and the map to the unit square the GP works in;
* :mod:`.objective`: the objective's call shape and the recorder of every evaluation;
* :mod:`.gp`, :mod:`.acquisition`, :mod:`.bayes`: the GP surrogate, the mixed maximisation of
  log expected improvement, and the loop;
* :mod:`.polish`: the nfs and alpha_z checks after the search, and the gradient refinement of
  alpha_z with the exact (CasADi) derivative;
* :mod:`.parsimony`: the smallest model within a tolerance of the best;
* :mod:`.result`: :class:`OptimizationResult`, :class:`History`, :class:`PolishReport`.
"""

from .exceptions import InvalidBoundsError, InvalidBudgetError, ObjectiveError, TuningError
from .objective import TuningObjective
from .optimize import OBJECTIVES, SearchOptions, optimize, optimize_fit
from .result import History, OptimizationResult, PolishReport, StageCost, Timings
from .space import SearchSpace

__all__ = [
    "OBJECTIVES",
    "History",
    "InvalidBoundsError",
    "InvalidBudgetError",
    "ObjectiveError",
    "OptimizationResult",
    "PolishReport",
    "SearchOptions",
    "SearchSpace",
    "StageCost",
    "Timings",
    "TuningError",
    "TuningObjective",
    "optimize",
    "optimize_fit",
]
