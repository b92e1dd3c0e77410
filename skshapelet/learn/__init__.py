"""Internals of shapelet learning.

Alg. 1 (search), Alg. 2-3 (thresholds), Alg. 4 (candidates), Alg. 5
(clustering), and the choices beyond the thesis (detection-aware refinement,
ambiguity, search budget).

Nothing here is public API: import the public names from ``skshapelet`` (and
``skshapelet.pipeline``, ``.metrics``, ``.datasets``, ``.io``, ``.plotting``).
"""
