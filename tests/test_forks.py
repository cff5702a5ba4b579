"""``biped_gaits.solve.forks``: calls side by side on forked processes, in order, their errors raised here."""

import os
import threading

import pytest

from biped_gaits.errors import InvalidInput
from biped_gaits.solve.forks import can_fork, checked_workers, default_workers, run_all

pytestmark = pytest.mark.skipif(not can_fork(), reason="forks on Linux only")


def test_the_calls_return_in_order_from_as_many_processes_as_asked():
    calls = [lambda k=k: (k, os.getpid()) for k in range(5)]
    for workers in (1, 2, 3, 7):
        results = run_all(calls, workers)
        assert [k for k, _ in results] == list(range(5))
        pids = [pid for _, pid in results]
        assert len(set(pids)) == min(workers, 5)
        assert pids[0] == os.getpid() and pids[min(workers, 5) % 5] == os.getpid()


def test_a_call_sees_the_state_of_the_parent_without_pickling_it():
    lock = threading.Lock()  # cannot be pickled: the children get it by forking
    assert run_all([lambda: lock.locked(), lambda: lock.locked()], 2) == [False, False]


def test_the_first_error_in_the_calls_order_is_raised_after_every_call_ended(tmp_path):
    def fails(message):
        raise ValueError(message)

    def writes():
        (tmp_path / "done").write_text("yes")
        return 1

    with pytest.raises(ValueError, match="second"):
        run_all([writes, lambda: fails("second"), lambda: fails("third")], 2)
    assert (tmp_path / "done").read_text() == "yes"


def test_a_child_that_dies_without_answering_is_an_error():
    with pytest.raises(ChildProcessError, match="code 3"):
        run_all([lambda: 1, lambda: os._exit(3)], 2)


def test_no_forking_off_the_main_thread():
    found = []
    thread = threading.Thread(target=lambda: found.append(default_workers(4)))
    thread.start()
    thread.join()
    assert found == [1]
    assert 1 <= default_workers(4) <= min(4, os.cpu_count() or 1)
    assert default_workers(1) == 1


@pytest.mark.parametrize("workers", [0, -1, 1.5, True, "2"])
def test_a_number_of_workers_that_is_not_a_positive_whole_number_is_refused(workers):
    with pytest.raises(InvalidInput, match="positive number of processes"):
        checked_workers(workers)
    assert checked_workers(None) is None and checked_workers(2) == 2
