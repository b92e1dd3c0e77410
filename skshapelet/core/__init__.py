"""Internals shared by every layer.

The clean input form, Eq. 3.6, the metric table and the window kernels, sampling
rates, settings, parallelism, model files.

Nothing here is public API: import the public names from ``skshapelet`` (and
``skshapelet.pipeline``, ``.metrics``, ``.datasets``, ``.io``, ``.plotting``).
"""
