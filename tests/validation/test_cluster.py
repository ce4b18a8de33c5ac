"""Batches of landings on dask.distributed: a real LocalCluster of 2 worker processes gives the
in-process table exactly; a worker killed mid-run has its batch run again, or the run stops with
one BatchError; never a landing silently missing."""
import os
import signal
import sys
import threading
import time
from pathlib import Path

import cloudpickle
import dask
import distributed
import pandas as pd
import pytest

import lumped
from lumped.batch import simulate_many
from lumped.errors import ParameterError
from validation.io import cluster as cluster_module
from validation.io.cluster import (BatchError, check_scheduler, deferred_signals, run_in_process,
                                   run_on_cluster, split_cases)

cloudpickle.register_pickle_by_value(sys.modules[__name__])  # the workers cannot import tests/

CASES = pd.DataFrame({"v0": [2.0, 3.0, 4.0, 5.0, 3.5, 2.5, 4.5, 3.2],
                      "mass": [20000.0, 25000.0, 30000.0, 22000.0, 27000.0, 24000.0, 21000.0,
                               33000.0]})


@pytest.fixture(scope="module")
def buffer():
    return lumped.load_buffer()


@pytest.fixture(scope="module")
def reference(buffer):
    return run_in_process(buffer, split_cases(CASES, 3))


def _cluster(allowed_failures: int):
    with dask.config.set({"distributed.scheduler.allowed-failures": allowed_failures}):
        return distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                        dashboard_address=None)


def test_a_local_cluster_of_two_workers_gives_the_in_process_table(buffer, reference):
    got = run_on_cluster(buffer, split_cases(CASES, 3), "local", jobs=2, progress=False)
    pd.testing.assert_frame_equal(got, reference)
    assert list(got.index) == list(CASES.index) and (got["error"] == "").all()


def test_more_batches_than_are_submitted_ahead_keep_their_order(buffer, monkeypatch):
    """16 one-landing batches with one batch a worker thread submitted ahead (2 at a time):
    each row is its landing's, in order, as in process."""
    cases = pd.concat([CASES, CASES.iloc[::-1]], ignore_index=True)
    monkeypatch.setattr(cluster_module, "QUEUED_BATCHES_PER_THREAD", 1)
    got = run_on_cluster(buffer, split_cases(cases, 1), "local", jobs=2, progress=False)
    pd.testing.assert_frame_equal(got, run_in_process(buffer, split_cases(cases, 1)))
    assert list(got.index) == list(cases.index)


def test_a_deferred_ctrl_c_is_raised_where_the_block_checks():
    """SIGINT inside the block is noted, not raised, until check(); the handler before the
    block is back after it; an ignored SIGTERM stays ignored."""
    before = signal.getsignal(signal.SIGINT)
    previous_term = signal.signal(signal.SIGTERM, signal.SIG_IGN)
    try:
        with deferred_signals() as check:
            os.kill(os.getpid(), signal.SIGINT)
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.05)            # the handler runs: nothing raised yet
            with pytest.raises(KeyboardInterrupt):
                check()
            assert signal.getsignal(signal.SIGTERM) is signal.SIG_IGN
        assert signal.getsignal(signal.SIGINT) is before
    finally:
        signal.signal(signal.SIGTERM, previous_term)


def test_a_deferred_signal_goes_to_the_handler_before_the_block_once():
    """A handler of its own (here one that counts) is called once, at the first check()."""
    calls = []
    previous = signal.signal(signal.SIGTERM, lambda signum, frame: calls.append(signum))
    try:
        with deferred_signals() as check:
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.05)
            assert calls == []
            check()
            check()
        assert calls == [signal.SIGTERM]
    finally:
        signal.signal(signal.SIGTERM, previous)


def _dies_once(marker: Path):
    def batch(buffer, cases):
        if 3.0 in set(cases["v0"]) and not marker.exists():  # the first batch, its first run
            marker.write_text(str(os.getpid()))
            os.kill(os.getpid(), signal.SIGKILL)
        return simulate_many(buffer, cases)
    return batch


def test_a_worker_killed_mid_run_has_its_batch_run_again(buffer, reference, tmp_path):
    marker = tmp_path / "killed"
    with _cluster(allowed_failures=3) as cluster:
        got = run_on_cluster(buffer, split_cases(CASES, 3), cluster.scheduler_address,
                             progress=False, batch_function=_dies_once(marker))
    assert marker.is_file()  # a worker did die, while running a batch
    pd.testing.assert_frame_equal(got, reference)


def _always_dies(buffer, cases):
    if 4.0 in set(cases["v0"]):
        os.kill(os.getpid(), signal.SIGKILL)
    return simulate_many(buffer, cases)


def test_a_batch_that_kills_every_worker_stops_the_run_with_one_error(buffer):
    with _cluster(allowed_failures=1) as cluster:
        with pytest.raises(BatchError, match=r"batch 0 \(landings 0-2\) killed the workers"):
            run_on_cluster(buffer, split_cases(CASES, 3), cluster.scheduler_address,
                           progress=False, batch_function=_always_dies)


def test_an_unreachable_scheduler_is_one_error():
    with pytest.raises(BatchError, match="cannot connect"):
        run_on_cluster(lumped.load_buffer(), split_cases(CASES, 3), "tcp://127.0.0.1:9",
                       progress=False)


@pytest.mark.parametrize("bad", ["tcp://host", "remote", "http://x:1", "tcp://:8786"])
def test_a_malformed_scheduler_is_named(bad):
    with pytest.raises(ParameterError, match="--scheduler"):
        check_scheduler(bad)


def _kill_one_worker_when_busy(cluster, killed: list):
    """Wait until the cluster's workers run a landing batch, then SIGKILL one of them."""
    with distributed.Client(cluster.scheduler_address) as client:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            busy = [w for w, tasks in client.processing().items() if tasks]
            if busy:
                pid = client.run(os.getpid, workers=[busy[0]])[busy[0]]
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
                return
            time.sleep(0.05)


def test_a_sweep_whose_worker_is_killed_stops_with_one_error_and_no_csv(tmp_path, capsys):
    """`hpbuffer sweep --scheduler tcp://...` on a cluster that allows no worker death: a
    worker killed mid-run ends the sweep with one error line naming the batch, and no CSV."""
    from validation.cli import main
    out = tmp_path / "s.csv"
    with _cluster(allowed_failures=0) as cluster:
        killed = []
        killer = threading.Thread(target=_kill_one_worker_when_busy, args=(cluster, killed))
        killer.start()
        status = main(["sweep", "--count", "400", "--batch-size", "50", "--no-progress",
                       "--scheduler", cluster.scheduler_address, "--out", str(out)])
        killer.join()
    assert killed and status == 2 and not out.exists()
    err = [line for line in capsys.readouterr().err.splitlines()
           if line.startswith("hpbuffer sweep")]
    assert len(err) == 1 and "killed the workers" in err[0] and "batch" in err[0], err


def test_the_sweep_table_is_the_same_in_process_and_on_two_workers(tmp_path):
    from validation.cli import main
    tables = []
    for extra in (["--jobs", "1"], ["--jobs", "2"]):
        out = tmp_path / f"s{len(tables)}.csv"
        assert main(["sweep", "--count", "10", "--batch-size", "3", "--no-progress",
                     "--seed", "4", "--out", str(out), *extra]) == 0
        tables.append(pd.read_csv(out))
    pd.testing.assert_frame_equal(tables[0], tables[1])
    assert list(tables[0].columns[:3]) == ["v0_m_s", "mass_kg", "error"]
