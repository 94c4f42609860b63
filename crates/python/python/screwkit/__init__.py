"""screwkit: screw-theory kinematics of closed-loop mechanisms, from Python.

A thin layer over the same Rust library crates as the ``screwkit`` command line: the same
numbers, the same documents (``Mechanism.mobility()`` is ``screwkit mobility --json``,
``Solution.to_dict()`` is ``screwkit solve --json``, ``sweep`` rows are ``screwkit sweep
--format json``'s) and the same error messages.

This file owns only the Dask paths of :func:`sweep` and :func:`tolerance`; everything else is
the extension module ``screwkit._screwkit``.
"""

from ._screwkit import (
    GraphError,
    KinematicsError,
    Mechanism,
    Solution,
    Trajectory,
    load,
    sweep_configurations,
    sweep_document,
    sweep_row,
    tolerance_document,
    tolerance_samples,
)

# Errors raised by the extension carry these; an error made in Python has them as None.
for _cls in (GraphError, KinematicsError):
    for _name in ("path", "line", "column", "help"):
        setattr(_cls, _name, None)
del _cls, _name

__all__ = [
    "GraphError",
    "KinematicsError",
    "Mechanism",
    "Solution",
    "Trajectory",
    "load",
    "sweep",
    "sweep_document",
    "tolerance",
]


def _row(path, vary, index, options):
    # A module-level function, so that Dask can send it to worker processes by reference.
    from screwkit import sweep_row

    return sweep_row(path, vary, index, **options)


def sweep(
    path,
    vary,
    task="mobility",
    client=None,
    *,
    params=None,
    set=None,
    input=None,
    tolerance=None,
    finite=False,
    jobs=None,
):
    """One task (``"mobility"`` or ``"solve"``) over a grid of param values.

    ``vary`` maps each varied param to a list of values or to a range as the command line writes
    it (``"6..48/6"``, ``"1.0..2.0:11"``); several params make their cartesian product, the first
    changing slowest. Returns the rows of ``screwkit sweep --format json``, one dict per
    configuration in sweep order. A configuration that fails is a row with ``status`` and
    ``error``. With a ``dask.distributed`` ``client``, the configurations run on its workers and
    the rows are the same (but for the times they report); without one, on ``jobs`` threads.
    """
    options = dict(
        task=task,
        params=params,
        set=set,
        input=input,
        tolerance=tolerance,
        finite=finite,
    )
    path = str(path)
    if client is None:
        return sweep_document(path, vary, jobs=jobs, **options)["rows"]
    # Checks everything (raising as the local sweep does) before anything is sent.
    count = len(sweep_configurations(path, vary, **options))
    vary = dict(vary)
    futures = client.map(
        _row,
        [path] * count,
        [vary] * count,
        list(range(count)),
        [options] * count,
        pure=False,
    )
    return client.gather(futures)


def _samples(path, sigma, start, end, options):
    # Module level, as _row: Dask sends it to the workers by reference.
    from screwkit import tolerance_samples

    return tolerance_samples(path, sigma, start, end, **options)


def tolerance(
    path,
    sigma,
    points=None,
    samples=0,
    seed=1,
    client=None,
    *,
    set=None,
    input=None,
    params=None,
    jobs=None,
    block=256,
):
    """How manufacturing errors in the params scatter the points, at one configuration.

    ``sigma`` maps each toleranced param to one standard deviation of its error, a number (SI)
    or an expression with its unit (``{"a": "0.1 mm"}``); ``set`` gives the inputs' values as
    for :meth:`Mechanism.solve`. Returns the document of ``screwkit tolerance --json``: for
    each point (all, or those in ``points``) the first-order covariance from the exact design
    sensitivities, each param's one-sigma displacement, and with ``samples`` > 0 a Monte Carlo
    of that many designs drawn with ``seed`` beside it. Sample *i* of a seed is the same however
    the run is split, so with a ``dask.distributed`` ``client`` the designs are solved on its
    workers in blocks of ``block`` and the document is the local run's; without one, on ``jobs``
    threads.
    """
    path = str(path)
    sigma = dict(sigma)
    options = dict(points=points, set=set, input=input, params=params, seed=seed)
    if client is None or samples == 0:
        return tolerance_document(path, sigma, samples=samples, jobs=jobs, **options)
    # Checks everything (raising as the local run does) before anything is sent.
    tolerance_document(path, sigma, **options)
    starts = list(range(0, samples, block))
    futures = client.map(
        _samples,
        [path] * len(starts),
        [sigma] * len(starts),
        starts,
        [min(s + block, samples) for s in starts],
        [options] * len(starts),
        pure=False,
    )
    results = [r for part in client.gather(futures) for r in part]
    return tolerance_document(path, sigma, samples=samples, results=results, **options)
