"""LubRough Python tools: viscosity correlations, suspension-balance analysis and helpers.

Import the submodules directly, e.g. ``from lubrough import correlations, sbm``
(with ``tools/`` on ``sys.path``).
"""
