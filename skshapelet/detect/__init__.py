"""Internals of event detection.

Alg. 6 in batch and incremental form, the estimator, online detection, time gaps
and stream sources.

Nothing here is public API: import the public names from ``skshapelet`` (and
``skshapelet.pipeline``, ``.metrics``, ``.datasets``, ``.io``, ``.plotting``).
"""
