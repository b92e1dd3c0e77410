"""Internals of the preprocessing transformers.

Gravity compensation and task frame (Eq. 3.11-3.13), resampling, the n_p
normaliser.

Nothing here is public API: import the public names from ``skshapelet`` (and
``skshapelet.pipeline``, ``.metrics``, ``.datasets``, ``.io``, ``.plotting``).
"""
