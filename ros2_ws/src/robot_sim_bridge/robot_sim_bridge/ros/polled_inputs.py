"""The bridge's 1 kHz inputs, read by the loop thread itself: a raw rcl WaitSet, no executor.

Each subscription lives in a callback group the executor never executes (``NeverExecuteGroup``),
so the executor (services, parameters, the status timer) never dispatches a Python callback
per message. ``PolledInputs.poll(timeout)`` drains every queued message of every subscription
(``take_message`` until None, at most ``max_per_poll`` per subscription per call: bounded work
per loop cycle, the rest stays queued for the next one) and hands each to its handler; when
nothing is queued it first blocks in the WaitSet for up to ``timeout`` wall seconds.
Returns the number of messages handled.

Costs measured here (scripts/bench_bridge.py, issue 12): a take that finds nothing ~0.7 us, a raw
take (``raw=True``: the serialized bytes, no Python message built) ~2 us, a take that builds a
JointState ~14 us, one WaitSet wait ~25 us however many entities (the rmw attaches and detaches
its conditions every call). Hence: drain by takes first, wait only when nothing was queued.
"""
from __future__ import annotations

from typing import Callable

from rclpy.callback_groups import CallbackGroup
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node


class NeverExecuteGroup(CallbackGroup):
    """Callback group whose entities the executor never waits on or executes."""

    def can_execute(self, entity) -> bool:
        return False

    def beginning_execution(self, entity) -> bool:
        return False

    def ending_execution(self, entity) -> None:
        return None


class PolledInputs:
    """Subscriptions drained by their owner's thread through one WaitSet."""

    def __init__(self, node: Node, max_per_poll: int = 200):
        self.node = node
        self.max_per_poll = int(max_per_poll)
        self._group = NeverExecuteGroup()
        self._subs: list = []          # Subscription objects (kept alive, topic names)
        self._takes: list = []         # (C handle, msg_type, raw, handler)
        self._waitset = None

    def add(self, msg_type, topic: str, qos, handler: Callable, raw: bool = False) -> None:
        """Subscribe ``topic``; ``handler(msg)`` runs in the polling thread (``msg`` the
        serialized bytes when ``raw``)."""
        sub = self.node.create_subscription(msg_type, topic, lambda _msg: None, qos,
                                            callback_group=self._group)
        self._subs.append(sub)
        self._takes.append((sub.handle, msg_type, bool(raw), handler))
        self._waitset = _rclpy.WaitSet(len(self._subs), 0, 0, 0, 0, 0,
                                       self.node.context.handle)

    def publisher_count(self, topic: str) -> int:
        """Matched publishers of the polled subscription of ``topic`` (0 if not subscribed)."""
        for sub in self._subs:
            if sub.topic_name.lstrip("/") == topic.lstrip("/") or sub.topic_name.endswith("/" + topic):
                return sub.get_publisher_count()
        return 0

    def _drain(self) -> int:
        handled = 0
        limit = self.max_per_poll
        for handle, msg_type, raw, handler in self._takes:
            with handle:
                take = handle.take_message
                for _ in range(limit):
                    taken = take(msg_type, raw)
                    if taken is None:
                        break
                    handler(taken[0])
                    handled += 1
        return handled

    def poll(self, timeout: float) -> int:
        """Handle the queued messages; with none queued, wait up to ``timeout`` s first."""
        handled = self._drain()
        if handled or timeout <= 0.0 or self._waitset is None:
            return handled
        ws, takes = self._waitset, self._takes
        entered = []
        try:
            for handle, _, _, _ in takes:
                handle.__enter__()
                entered.append(handle)
            ws.clear_entities()
            for handle in entered:
                ws.add_subscription(handle)
            ws.wait(int(timeout * 1e9))
        finally:
            for handle in reversed(entered):
                handle.__exit__(None, None, None)
        return self._drain()
