"""Run batches of landings on dask.distributed: a LocalCluster on this machine, or the cluster
of a running scheduler (``dask scheduler`` / ``dask worker``) named by its address.

Each batch is one :func:`lumped.simulate_many` call on one worker; the rows come back in the
cases' order whatever the order the batches finish in, so the table equals the in-process one
(:func:`run_in_process`) for the same cases and batch split. A worker that dies (killed, out of
memory) has its batch run again by Dask on another worker, up to
``distributed.scheduler.allowed-failures`` times; past that the run stops with one
:class:`BatchError` and no landing is silently missing. dask.distributed is imported only when a
cluster is used, so ``hpbuffer --help`` stays cheap.
"""
from __future__ import annotations

import logging
import os
import signal
import sys
import time
from contextlib import contextmanager
from typing import Callable, Sequence

import pandas as pd
from tqdm import tqdm

from lumped.batch import simulate_many
from lumped.errors import LumpedError, ParameterError
from lumped.parameters import BufferParameters

LOCAL = "local"
CONNECT_TIMEOUT_S = 10.0
POLL_S = 0.1
"""How often the main thread looks for finished batches and for a deferred signal, s."""
DEFERRED_SIGNALS = (signal.SIGINT, signal.SIGTERM)
QUEUED_BATCHES_PER_THREAD = 4
"""Batches submitted ahead per worker thread (:func:`_gather_in_order`)."""
DEFAULT_BATCH_SIZE = 32


class BatchError(LumpedError, RuntimeError):
    """A batch of landings that could not be run: its workers died, or the cluster went away."""


def check_scheduler(scheduler: str) -> str:
    """``scheduler`` if it is 'local' or a tcp:// address; else ParameterError naming it."""
    if scheduler == LOCAL:
        return scheduler
    host, _, port = scheduler.removeprefix("tcp://").rpartition(":")
    if not scheduler.startswith("tcp://") or not host or not port.isdigit():
        raise ParameterError(f"--scheduler must be 'local' or tcp://HOST:PORT, got "
                             f"{scheduler!r}")
    return scheduler


def split_cases(cases: pd.DataFrame, batch_size: int) -> list[pd.DataFrame]:
    """``cases`` in consecutive batches of ``batch_size`` rows (the last one shorter)."""
    if batch_size < 1:
        raise ParameterError(f"--batch-size must be at least 1, got {batch_size}")
    return [cases.iloc[i:i + batch_size] for i in range(0, len(cases), batch_size)]


def run_in_process(buffer: BufferParameters, batches: Sequence[pd.DataFrame],
                   progress: bool = False,
                   batch_function: Callable = simulate_many) -> pd.DataFrame:
    """Every batch in this process, in order: the reference of :func:`run_on_cluster`."""
    bar = _bar(batches, progress)
    tables = []
    for batch in batches:
        tables.append(batch_function(buffer, batch))
        bar.update(len(batch))
    bar.close()
    return pd.concat(tables) if tables else pd.DataFrame()


def run_batches(buffer: BufferParameters, batches: Sequence[pd.DataFrame], scheduler: str,
                jobs: int, progress: bool = True) -> pd.DataFrame:
    """The batches on ``scheduler`` ('local' with ``jobs`` > 1: a LocalCluster of ``jobs``
    processes; 'local' with ``jobs`` 1: in this process; tcp://...: that cluster); rows in the
    order of the batches, each batch's as :func:`lumped.simulate_many` returns them."""
    check_scheduler(scheduler)
    if jobs < 1:
        raise ParameterError(f"--jobs must be at least 1, got {jobs}")
    if scheduler == LOCAL and jobs == 1:
        return run_in_process(buffer, batches, progress)
    return run_on_cluster(buffer, batches, scheduler, jobs, progress)


def run_on_cluster(buffer: BufferParameters, batches: Sequence[pd.DataFrame], scheduler: str,
                   jobs: int = 2, progress: bool = True,
                   batch_function: Callable = simulate_many) -> pd.DataFrame:
    """The batches on a dask.distributed cluster (see :func:`run_batches`); ``batch_function``
    (buffer, cases) -> table runs on the workers (simulate_many unless a test swaps it)."""
    import distributed  # heavy (tornado, the scheduler): only when a cluster runs
    cluster = None
    with deferred_signals() as check_signals:
        try:
            if scheduler == LOCAL:
                cluster = distributed.LocalCluster(n_workers=jobs, threads_per_worker=1,
                                                   processes=True, dashboard_address=None,
                                                   silence_logs=logging.CRITICAL)   # failures are ours to report (BatchError)
                address = cluster.scheduler_address
            else:
                address = scheduler
            try:
                client = distributed.Client(address, timeout=CONNECT_TIMEOUT_S)
            except (OSError, TimeoutError) as error:
                raise BatchError(f"--scheduler {scheduler}: cannot connect ({error})") from None
            with client:
                table = _gather_in_order(client, buffer, batches, batch_function, progress,
                                         distributed, check_signals)
        finally:
            if cluster is not None:
                cluster.close()
        check_signals()   # one noted while the cluster closed
        return table


@contextmanager
def deferred_signals():
    """Within the block SIGINT and SIGTERM are noted, not raised; the block calls the yielded
    ``check()`` where it may stop, and it raises then what the signal would have raised
    (KeyboardInterrupt; for SIGTERM the previous handler's SystemExit, see
    validation.cli.termination_as_exit).

    A Dask client waits on its own thread's event loop: an exception raised in the main thread
    inside one of its blocking calls leaves the client unable to close (Client.close then times
    out after 20 s, twice, and the TimeoutError replaces the Ctrl-C). Raised between the calls,
    the client cancels, closes and the cluster stops in a few seconds. A signal ignored before
    the block stays ignored; outside the main thread nothing is deferred."""
    noted: list[int] = []
    previous = {}
    try:
        for signum in DEFERRED_SIGNALS:
            if signal.getsignal(signum) is not signal.SIG_IGN:
                previous[signum] = signal.signal(signum, lambda number, frame: noted.append(number))
    except ValueError:  # not the main thread
        previous = {}

    def check():
        if noted:
            _act_on(noted.pop(0), previous)
    try:
        yield check
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, signal.SIG_DFL if handler is None else handler)


def _act_on(signum: int, previous: dict) -> None:
    """Do what ``signum``'s handler before the deferral would have done: call it (Python's
    default_int_handler raises KeyboardInterrupt, termination_as_exit's SystemExit), or, for
    the default action (SIG_DFL, or None: set outside Python), deliver it again undeferred."""
    handler = previous[signum]
    if callable(handler):
        handler(signum, None)
        return
    signal.signal(signum, signal.SIG_DFL)
    os.kill(os.getpid(), signum)


def _gather_in_order(client, buffer, batches, batch_function, progress, distributed,
                     check_signals=lambda: None) -> pd.DataFrame:
    """The batches' tables in the batches' order, at most QUEUED_BATCHES_PER_THREAD batches a
    worker thread submitted ahead (more as they finish): thousands of tasks submitted at once
    keep the scheduler deserialising them for tens of seconds, deaf to a cancel and to the
    client's close (a Ctrl-C then took 45 s). ``check_signals`` is called between waits."""
    window = QUEUED_BATCHES_PER_THREAD * max(1, sum(client.nthreads().values()))
    submitted = []

    def submit(i):
        # the buffer travels with each task (a few kB): scattered data would die with its worker
        submitted.append(client.submit(batch_function, buffer, batches[i], pure=False,
                                       key=f"landings-{i}"))
        return submitted[-1]
    finished = distributed.as_completed([submit(i) for i in range(min(window, len(batches)))])
    index = {future.key: i for i, future in enumerate(submitted)}
    tables = [None] * len(batches)
    bar = _bar(batches, progress)
    try:
        while not finished.is_empty():
            for future in finished.next_batch(block=False):
                if future.status != "finished":
                    raise _failure(submitted, batches, distributed)
                i = index[future.key]
                tables[i] = _checked(future.result(), i, batches)
                bar.update(len(batches[i]))
                if len(submitted) < len(batches):
                    finished.add(submit(len(submitted)))
                    index[submitted[-1].key] = len(submitted) - 1
            check_signals()
            if not finished.has_ready():
                time.sleep(POLL_S)
    except BaseException:  # Ctrl-C, SIGTERM, a failed batch: drop what is still queued
        client.cancel(submitted)
        raise
    finally:
        bar.close()
    return pd.concat(tables) if tables else pd.DataFrame()


def _span(i, batches) -> str:
    rows = batches[i].index
    return f"batch {i} (landings {rows[0]}-{rows[-1]})"


def _failure(futures, batches, distributed) -> BatchError:
    """One BatchError for the first batch (in order) that has failed by now: a task that
    killed its workers, an error raised in it, or the cluster gone (its batches cancelled)."""
    failed = [(i, f) for i, f in enumerate(futures) if f.status == "error"]
    if failed:
        i, future = failed[0]
        error = future.exception()
        if isinstance(error, distributed.KilledWorker):
            return BatchError(f"{_span(i, batches)} killed the workers that ran it ({error}); "
                              "nothing was written")
        return BatchError(f"{_span(i, batches)} failed: {type(error).__name__}: {error}; "
                          "nothing was written")
    cancelled = [i for i, f in enumerate(futures) if f.status == "cancelled"]
    where = _span(cancelled[0], batches) if cancelled else "a batch"
    return BatchError(f"{where} was dropped by the cluster (scheduler or workers gone); "
                      "nothing was written")


def _checked(table: pd.DataFrame, i: int, batches) -> pd.DataFrame:
    if len(table) != len(batches[i]):
        raise BatchError(f"{_span(i, batches)} returned {len(table)} rows for "
                         f"{len(batches[i])} landings")
    return table


def _bar(batches, progress: bool):
    return tqdm(total=sum(len(b) for b in batches), unit="landing", disable=not progress,
                file=sys.stderr)
