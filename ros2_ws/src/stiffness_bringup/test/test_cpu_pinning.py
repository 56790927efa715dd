"""cpu_pinning (pure plan and the Linux affinity calls) and process_graph's ``cpus`` (no ROS)."""
import os
import subprocess
import sys

import pytest

from stiffness_bringup import cpu_pinning as cp
from stiffness_bringup.process_graph import NodeProcess

#: a helper process's first line: Ctrl-C raises KeyboardInterrupt even when this test runs
#: under a shell's background job (`cmd &`), which starts every child with SIGINT ignored (a
#: plain Python then keeps ignoring it and waits for the stop's SIGTERM, 10 s later)
CTRL_C = "import signal; signal.signal(signal.SIGINT, signal.default_int_handler); "
NAMES = ["bag_recorder", "nullspace_controller", "stiffness_identifier", "sim_bridge"]


def test_cpu_lists_parse_like_taskset_and_bad_ones_say_why():
    assert cp.parse_cpu_list("1") == (1,)
    assert cp.parse_cpu_list("3,0-2,2") == (0, 1, 2, 3)
    for bad, why in (("", "empty"), ("a", "not N or N-M"), ("2-1", "not a range"),
                     ("-1", "not N or N-M"), ("0,,1", "empty")):
        with pytest.raises(ValueError, match=why):
            cp.parse_cpu_list(bad)
    assert cp.check_mode("auto") == "auto" and cp.check_mode("1:0") == "1:0"
    for bad in ("on", "1", "1:", ":0", "x:0"):
        with pytest.raises(ValueError):
            cp.check_mode(bad)


def test_auto_puts_the_chain_on_the_highest_cpu_and_the_rest_beside_it():
    p = cp.plan("auto", NAMES, {0, 1})
    assert p == {"sim_bridge": (1,), "nullspace_controller": (1,), "bag_recorder": (0,),
                 "stiffness_identifier": (0,), cp.RUNNER: (0,)}
    p4 = cp.plan("auto", NAMES + ["vsa_plan_controller"], [5, 2, 3, 7])
    assert p4["sim_bridge"] == p4["vsa_plan_controller"] == (7,)
    assert p4["bag_recorder"] == p4[cp.RUNNER] == (2, 3, 5)
    assert cp.plan("auto", NAMES, {3}) == {}           # one CPU: nothing to separate
    assert cp.plan("off", NAMES, {0, 1}) == {}
    text = cp.describe(p)
    assert "nullspace_controller, sim_bridge on CPU 1" in text and "on CPU 0" in text
    assert cp.describe({}) == "cpu pinning off"


def test_explicit_lists_must_be_available_and_apart():
    p = cp.plan("0:1", NAMES, {0, 1})
    assert p["sim_bridge"] == (0,) and p["bag_recorder"] == p[cp.RUNNER] == (1,)
    with pytest.raises(ValueError, match=r"CPU\(s\) \[2\] not available"):
        cp.plan("2:0", NAMES, {0, 1})
    with pytest.raises(ValueError, match="overlap"):
        cp.plan("0-1:1", NAMES, {0, 1})


def _sleeper():
    return subprocess.Popen([sys.executable, "-c", "import threading, time\n"
                             "threading.Thread(target=time.sleep, args=(30,)).start()\n"
                             "time.sleep(30)"])


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="needs two allowed CPUs")
def test_pin_moves_every_thread_and_affinity_reads_it_back():
    cpu = max(os.sched_getaffinity(0))
    proc = _sleeper()
    try:
        for _ in range(100):          # wait for its second thread
            if len(os.listdir(f"/proc/{proc.pid}/task")) >= 2:
                break
            subprocess.run(["sleep", "0.02"])
        assert len(os.listdir(f"/proc/{proc.pid}/task")) >= 2
        assert cp.pin(proc.pid, [cpu]) == ""
        for tid in os.listdir(f"/proc/{proc.pid}/task"):
            assert os.sched_getaffinity(int(tid)) == {cpu}
        assert cp.affinity(proc.pid) == (cpu,)
        refused = cp.pin(proc.pid, [4096])           # no such CPU: refused with the reason
        assert "refused" in refused and cp.affinity(proc.pid) == (cpu,)
    finally:
        proc.kill()
        proc.wait()
    assert cp.affinity(proc.pid) is None
    assert "No such file" in cp.pin(proc.pid, [cpu])


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="needs two allowed CPUs")
def test_node_process_starts_on_its_cpus(tmp_path):
    cpu = min(os.sched_getaffinity(0))
    # a daemon thread: SIGINT ends the process at once (a non-daemon one held it to the SIGTERM)
    code = f"{CTRL_C}import threading, time; " \
           "threading.Thread(target=time.sleep, args=(30,), daemon=True).start(); " \
           "print('up', flush=True); time.sleep(30)"
    proc = NodeProcess("pinned", [sys.executable, "-c", code], dict(os.environ), tmp_path,
                       cpus=[cpu])
    try:
        proc.wait_for("up", 20)
        assert proc.pin_error == ""
        assert cp.affinity(proc.pid) == (cpu,)      # the thread made after the pin inherits it
        assert proc.repin() == ""
    finally:
        proc.stop(timeout=2)


def test_chain_cpus_come_from_the_environment_for_chain_nodes_only():
    env = {cp.CHAIN_ENV: "1"}
    assert cp.chain_cpus("sim_bridge", env) == ((1,), "")
    assert cp.chain_cpus("vsa_plan_controller", env) == ((1,), "")
    assert cp.chain_cpus("bag_recorder", env) == (None, "")
    assert cp.chain_cpus("sim_bridge", {}) == (None, "")
    cpus, why = cp.chain_cpus("sim_bridge", {cp.CHAIN_ENV: "one"})
    assert cpus is None and "NSC_CHAIN_CPUS ignored" in why and "not N or N-M" in why


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="needs two allowed CPUs")
def test_a_graph_puts_its_chain_nodes_on_the_chain_cpus(monkeypatch, tmp_path):
    from stiffness_bringup.process_graph import ProcessGraph
    cpu = max(os.sched_getaffinity(0))
    monkeypatch.setenv(cp.CHAIN_ENV, str(cpu))
    code = f"{CTRL_C}import time; print('up', flush=True); time.sleep(30)"
    with ProcessGraph(log_dir=tmp_path) as graph:
        bridge = graph.start("sim_bridge", [sys.executable, "-c", code], ready="up")
        other = graph.start("bag_recorder", [sys.executable, "-c", code], ready="up")
        assert cp.affinity(bridge.pid) == (cpu,)
        assert cp.affinity(other.pid) == tuple(sorted(os.sched_getaffinity(0)))
