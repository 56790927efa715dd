"""The node container's command line and thread naming (pure: no node is started)."""
from __future__ import annotations

import pytest

from stiffness_bringup import composition
from stiffness_bringup.composition import Member

BRIDGE = "robot_sim_bridge/sim_bridge"
CONTROLLER = "nullspace_stiffness_controller/nullspace_controller"


def test_parse_splits_one_group_per_node_with_its_own_arguments():
    argv = ["--node", BRIDGE, "--ros-args", "-r", "__node:=sim_bridge", "-p", "lockstep:=true",
            "--node", CONTROLLER]
    assert composition.parse(argv) == [
        Member(BRIDGE, ("--ros-args", "-r", "__node:=sim_bridge", "-p", "lockstep:=true")),
        Member(CONTROLLER, ())]


def test_command_is_the_inverse_of_parse():
    members = [Member(BRIDGE, ("--ros-args", "-p", "a:=1")),
               Member(CONTROLLER, ("--ros-args", "--params-file", "/x.yaml"))]
    assert composition.parse(composition.command(members)) == members


@pytest.mark.parametrize("argv, reason", [
    ([], "no node to run"),
    ([BRIDGE], "expected '--node' first"),
    (["--node", "robot_sim_bridge/nope"], "is not a composable node"),
    (["--node", BRIDGE, "--node"], "group 2 names no package/executable"),
    (["--node", BRIDGE, "-p", "a:=1"], "must start with --ros-args"),
])
def test_parse_refuses_with_the_reason(argv, reason):
    with pytest.raises(ValueError, match=reason):
        composition.parse(argv)


def test_every_component_names_a_module_and_class():
    for component, target in composition.COMPONENTS.items():
        package, exe = component.split("/")
        module, cls = target.split(":")
        assert module.startswith(package + ".") and cls and exe


def test_thread_names_fit_linux_and_map_back_to_their_member():
    names = [composition.thread_name(i, n)
             for i, n in enumerate(["sim_bridge", "nullspace_controller"])]
    assert names == ["n0:sim_bridge", "n1:nullspace_co"]
    assert all(len(n) <= composition.COMM_LEN for n in names)
    assert [composition.member_of(n, 2) for n in names] == [0, 1]
    assert composition.member_of("dds.shm.7410", 2) is None
    assert composition.member_of("python3", 2) is None
    assert composition.member_of("n1:x", 1) is None      # only the container's members count
