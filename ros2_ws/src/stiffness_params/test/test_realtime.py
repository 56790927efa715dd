"""stiffness_params.realtime: a thread goes to SCHED_FIFO and back, or says why it cannot."""
import os
import threading

from stiffness_params.realtime import current_policy, set_fifo


def _in_thread(fn):
    out = []
    t = threading.Thread(target=lambda: out.append(fn()))
    t.start()
    t.join()
    return out[0]


def test_fifo_and_back_in_one_thread_only():
    def body():
        err = set_fifo(7)
        during = current_policy()
        back = set_fifo(0)
        return err, during, back, current_policy()

    err, during, back, after = _in_thread(body)
    main = current_policy()
    assert main == "normal"                       # the calling thread only, not the process
    if err:                                       # no CAP_SYS_NICE here: the reason, unchanged
        assert "refused" in err and during == "normal"
    else:
        assert during == "fifo 7"
    assert back == "" and after == "normal"


def test_out_of_range_is_refused_with_the_reason():
    assert "outside 0..98" in set_fifo(99) and "outside" in set_fifo(-1)
    assert current_policy() == "normal"
    assert os.sched_getscheduler(0) != os.SCHED_FIFO
