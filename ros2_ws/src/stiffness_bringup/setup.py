"""ament_python package stiffness_bringup: graphs, launchers, experiment runner, graph client."""
from glob import glob

from setuptools import find_packages, setup

PACKAGE = "stiffness_bringup"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml", "README.md"]),
        ("share/" + PACKAGE + "/launch", glob("launch/*.py")),
        ("share/" + PACKAGE + "/foxglove", glob("foxglove/*.json")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Null-space stiffness maintainers",
    maintainer_email="maintainers@nullspace-stiffness.org",
    description="Launching the null-space stiffness graph in one place: process launcher, graph "
                "table, launch files, experiment runner, in-process graph client.",
    license="Apache-2.0",
    entry_points={"console_scripts": [
        "experiment_graph = stiffness_bringup.launch_graph:main",
        "node_container = stiffness_bringup.node_container:main",
    ]},
)
