"""Suite-wide test order: the longest files first, so two pytest-xdist workers end together.

scripts/test.sh runs two workers with ``--dist loadfile --no-loadscope-reorder``: each file goes
to one worker (its module-scoped graph stays in one process), in the order collected here. With
xdist's own order (most tests first) the one-test end-to-end files ran last, and a 25 s file
started by the last free worker set the suite's end. The weight of a file is its heaviest mark:

    slow (an end-to-end run, 10-30 s)  >  ros (starts node processes, 1-15 s)  >  neither (< 1 s)

Within a weight the collection order stays, and so does the order of the tests in a file.
"""
from __future__ import annotations


def _weight(item) -> int:
    if item.get_closest_marker("slow") is not None:
        return 0
    if item.get_closest_marker("ros") is not None:
        return 1
    return 2


def pytest_collection_modifyitems(session, config, items) -> None:
    weight: dict[str, int] = {}
    for item in items:
        path = item.nodeid.split("::", 1)[0]
        weight[path] = min(weight.get(path, 2), _weight(item))
    rank = {path: i for i, path in enumerate(weight)}
    items.sort(key=lambda it: (weight[it.nodeid.split("::", 1)[0]],
                               rank[it.nodeid.split("::", 1)[0]]))
