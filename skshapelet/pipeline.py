"""Pipelines that end in an event detector and expose its event methods.

scikit-learn's :class:`~sklearn.pipeline.Pipeline` forwards only the methods it
knows (``predict``, ``transform``, ``score``, ...). A pipeline ending in a
:class:`~skshapelet.WeakShapeletEventDetector` therefore offers ``predict``
(which returns the events) but not ``predict_events``, ``predict_labels`` or
``stream``. :class:`EventPipeline` is a ``Pipeline`` that adds them: each
transforms ``X`` with every step but the last and calls the final step's
method, exactly like ``Pipeline.predict`` does.

Everything else is the ordinary ``Pipeline``: ``fit``, ``score``,
``get_params``/``set_params`` with ``step__param`` names, ``clone``, slicing,
``GridSearchCV``, ``cross_validate``, joblib persistence.
"""

from __future__ import annotations

from sklearn.pipeline import Pipeline, make_pipeline
from sklearn.utils import get_tags
from sklearn.utils.metaestimators import available_if
from sklearn.utils.validation import check_is_fitted

__all__ = ["EventPipeline", "make_event_pipeline"]


def _final_step_has(method: str):
    """Return an ``available_if`` check: the final step has ``method``."""

    def check(self) -> bool:
        final = self.steps[-1][1]
        if _is_passthrough(final):
            raise AttributeError(
                f"this {type(self).__name__}'s final step is 'passthrough': it "
                f"has no {method!r}"
            )
        # raises AttributeError with the final step's name when it is missing
        getattr(final, method)
        return True

    return check


def _skip_set_output(step) -> bool:
    """True for a step whose output cannot be configured (no ``set_output``)."""
    return not hasattr(step, "set_output")


def _is_passthrough(step) -> bool:
    return step is None or (isinstance(step, str) and step == "passthrough")


class EventPipeline(Pipeline):
    """A :class:`~sklearn.pipeline.Pipeline` that exposes the detector's methods.

    Identical to ``Pipeline`` (same parameters, same behaviour) plus
    :meth:`predict_events`, :meth:`predict_labels` and :meth:`stream`, which
    are available when the final step has them, e.g. a
    :class:`~skshapelet.WeakShapeletEventDetector`. The event scorers of
    :mod:`skshapelet.metrics` call ``predict_events`` and so use it directly.

    Parameters
    ----------
    steps : list of tuple
        ``(name, estimator)`` pairs; every step but the last is a transformer,
        the last is usually a :class:`~skshapelet.WeakShapeletEventDetector`.
    transform_input : list of str, default=None
        See :class:`~sklearn.pipeline.Pipeline`.
    memory : str or object with the joblib.Memory interface, default=None
        Caches the fitted transformers, see :class:`~sklearn.pipeline.Pipeline`.
    verbose : bool, default=False
        Print the time of every step's fit.

    Attributes
    ----------
    named_steps : :class:`~sklearn.utils.Bunch`
        The steps by name.
    n_features_in_ : int
        Number of input channels seen by the first step's ``fit``.
    feature_names_in_ : ndarray of str
        Input channel names seen by the first step's ``fit``.

    See Also
    --------
    make_event_pipeline : Build one with automatic step names.
    sklearn.pipeline.Pipeline : The parent class.

    Notes
    -----
    ``set_output(transform="pandas")`` configures every step that has
    ``set_output`` and skips the others; scikit-learn's ``Pipeline`` raises
    instead when a step with ``transform`` has no ``set_output``, which is the
    case of the detector (its ``transform`` returns a 2-D numpy array of best
    match distances).

    Its tags (``__sklearn_tags__``) take the input kinds (2-D, 3-D arrays,
    NaN) from the first step and require a target when a step does, so a
    pipeline of collection transformers and the detector is tagged like the
    detector; ``Pipeline`` itself keeps the 2-D tabular defaults.

    ``cross_val_predict(pipe, X, y)`` returns the events, as a 1-D object array
    of per-episode event lists in the order of ``X`` (``predict`` is the
    detector's events); scikit-learn accepts no other method name there, so
    ``method="predict_events"`` is refused, but gives nothing ``predict`` does
    not.

    Without metadata routing, ``**params`` of the event methods go to the final
    step's method, as in ``Pipeline.predict``.

    Examples
    --------
    >>> import numpy as np
    >>> from skshapelet import Downsampler, WeakShapeletEventDetector
    >>> from skshapelet.pipeline import make_event_pipeline
    >>> rng = np.random.RandomState(0)
    >>> bump = np.sin(np.linspace(0, np.pi, 24)) * 3
    >>> X, y = [], []
    >>> for i in range(20):                      # 50 Hz episodes of 4 s
    ...     x = rng.normal(0, 0.05, (200, 1))
    ...     if i % 2:
    ...         x[80:104, 0] += bump
    ...     X.append(x)
    ...     y.append({"bump"} if i % 2 else set())
    >>> pipe = make_event_pipeline(
    ...     Downsampler(25.0, source_rate=50.0),
    ...     WeakShapeletEventDetector(max_length=12, n_lengths=1, sigma_min=0.2,
    ...                               random_state=0),
    ... ).fit(X, y)
    >>> [(label, round(t, 2)) for label, t, _ in pipe.predict_events(X[1:2])[0]]
    [('bump', 1.64)]
    >>> pipe.predict_labels(X[:2]).tolist()
    [frozenset(), frozenset({'bump'})]
    >>> online = pipe.stream()       # zero-phase filters cannot run sample by sample
    Traceback (most recent call last):
    ...
    skshapelet.OnlineStepError: pipeline step 'downsampler' ...
    >>> import pandas as pd                   # episodes with a time index
    >>> frames = [pd.DataFrame(x, columns=["fz"], index=np.arange(200) / 50.0)
    ...           for x in X]
    >>> causal = make_event_pipeline(
    ...     Downsampler(25.0, causal=True),
    ...     WeakShapeletEventDetector(max_length=12, n_lengths=1, sigma_min=0.2,
    ...                               random_state=0),
    ... ).fit(frames, y)
    >>> online = causal.stream()     # 50 Hz samples in, one at a time
    >>> events = [e for x in X[1] for e in online.update(x)] + online.flush()
    >>> [e[:3] for e in events] == causal.predict_events(frames[1:2])[0]
    True
    """

    def _transform_all_but_last(self, X):
        Xt = X
        for _, _, transform in self._iter(with_final=False):
            Xt = transform.transform(Xt)
        return Xt

    @available_if(_final_step_has("predict_events"))
    def predict_events(self, X, **params):
        """Transform ``X`` with all steps but the last, then detect the events.

        Parameters
        ----------
        X : list of DataFrame, list of ndarray or 3-D ndarray
            Episodes in the form the first step accepts.
        **params : dict
            Passed to the final step's ``predict_events``.

        Returns
        -------
        events : ndarray of object of shape (n_episodes,)
            For every episode a list of ``(label, time, ...)`` tuples in time
            order, see
            :meth:`skshapelet.WeakShapeletEventDetector.predict_events`.
        """
        check_is_fitted(self)
        Xt = self._transform_all_but_last(X)
        return self.steps[-1][1].predict_events(Xt, **params)

    @available_if(_final_step_has("predict_labels"))
    def predict_labels(self, X, **params):
        """Transform ``X`` with all steps but the last, then predict label sets.

        Parameters
        ----------
        X : list of DataFrame, list of ndarray or 3-D ndarray
            Episodes in the form the first step accepts.
        **params : dict
            Passed to the final step's ``predict_labels``.

        Returns
        -------
        label_sets : ndarray of object of shape (n_episodes,)
            The labels detected in every episode, see
            :meth:`skshapelet.WeakShapeletEventDetector.predict_labels`.
        """
        check_is_fitted(self)
        Xt = self._transform_all_but_last(X)
        return self.steps[-1][1].predict_labels(Xt, **params)

    @available_if(_final_step_has("suggest_episodes_to_time"))
    def suggest_episodes_to_time(self, X, y, **params):
        """Transform ``X`` with all steps but the last, then suggest episodes to time.

        Parameters
        ----------
        X : list of DataFrame, list of ndarray or 3-D ndarray
            Episodes in the form the first step accepts.
        y : sequence of label sets or timed event lists
        **params : dict
            Passed to the final step's ``suggest_episodes_to_time``.

        Returns
        -------
        table : DataFrame
            See :meth:`skshapelet.WeakShapeletEventDetector.suggest_episodes_to_time`.
        """
        check_is_fitted(self)
        Xt = self._transform_all_but_last(X)
        return self.steps[-1][1].suggest_episodes_to_time(Xt, y, **params)

    @available_if(_final_step_has("stream"))
    def stream(self, **kwargs):
        """An :class:`~skshapelet.OnlineEventDetector` running the whole pipeline.

        Every step before the detector runs on each chunk of the stream; it
        must be causal (see :class:`~skshapelet.OnlineEventDetector`, Notes).

        Parameters
        ----------
        **kwargs
            Passed to :class:`~skshapelet.OnlineEventDetector`, e.g.
            ``start=`` and ``end=``, the planned tool positions of the episode
            for a ``TaskFrameTransformer(direction="auto")``.

        Returns
        -------
        online : OnlineEventDetector

        Raises
        ------
        skshapelet.OnlineStepError
            A TypeError, when a step cannot run sample by sample (e.g.
            ``Downsampler(causal=False)``, or ``TaskFrameTransformer()``
            without ``start``/``end``).
        """
        from .detect._online import OnlineEventDetector

        check_is_fitted(self)
        return OnlineEventDetector(self, **kwargs)

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        try:
            steps = [step for _, step in self.steps if not _is_passthrough(step)]
            if steps:
                first = get_tags(steps[0]).input_tags
                tags.input_tags.one_d_array = first.one_d_array
                tags.input_tags.two_d_array = first.two_d_array
                tags.input_tags.three_d_array = first.three_d_array
                tags.input_tags.allow_nan = first.allow_nan
                tags.target_tags.required = any(
                    get_tags(step).target_tags.required for step in steps)
        except (ValueError, AttributeError, TypeError):
            # steps not validated yet (not a list of (name, estimator) pairs)
            pass
        return tags

    def set_output(self, *, transform=None):
        """Set the output container of the steps that support it.

        Parameters
        ----------
        transform : {"default", "pandas"}, default=None
            Passed to ``set_output`` of every step that has one; steps without
            ``set_output`` (the detector) are left unchanged.

        Returns
        -------
        self : EventPipeline
        """
        if transform is None:
            return self
        for _, _, step in self._iter():
            if not _skip_set_output(step):
                step.set_output(transform=transform)
        return self


def make_event_pipeline(*steps, memory=None, transform_input=None, verbose=False):
    """Build an :class:`EventPipeline`, naming the steps after their classes.

    The event-pipeline twin of :func:`sklearn.pipeline.make_pipeline`.

    Parameters
    ----------
    *steps : list of estimators
        Transformers followed by a final estimator, usually a
        :class:`~skshapelet.WeakShapeletEventDetector`.
    memory : str or object with the joblib.Memory interface, default=None
        Caches the fitted transformers.
    transform_input : list of str, default=None
        See :class:`~sklearn.pipeline.Pipeline`.
    verbose : bool, default=False
        Print the time of every step's fit.

    Returns
    -------
    pipeline : EventPipeline

    See Also
    --------
    EventPipeline : The pipeline class.

    Examples
    --------
    >>> from skshapelet import (Downsampler, GravityCompensator,
    ...                         TaskFrameTransformer, WeakShapeletEventDetector)
    >>> pipe = make_event_pipeline(GravityCompensator(), TaskFrameTransformer(),
    ...                            Downsampler(25.0), WeakShapeletEventDetector())
    >>> [name for name, _ in pipe.steps]
    ['gravitycompensator', 'taskframetransformer', 'downsampler', \
'weakshapeleteventdetector']
    """
    named = make_pipeline(*steps).steps
    return EventPipeline(named, memory=memory, transform_input=transform_input,
                         verbose=verbose)
