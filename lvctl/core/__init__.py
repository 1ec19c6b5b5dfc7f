"""The core layer: smooth CasADi tables shared by the environment and the models.

* :mod:`lvctl.core.interp`: smooth piecewise-cubic tables written into a CasADi graph
  (``smooth_table``);
* :mod:`lvctl.core.tables`: the same tables with their numbers as run-time inputs
  (``HermiteTable``), used by the compiled optimiser kernels.
"""
