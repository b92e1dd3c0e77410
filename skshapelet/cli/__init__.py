"""Internals of the command line.

Argument parsing and commands, the demo, replay of recordings.

Nothing here is public API: import the public names from ``skshapelet`` (and
``skshapelet.pipeline``, ``.metrics``, ``.datasets``, ``.io``, ``.plotting``).
"""
