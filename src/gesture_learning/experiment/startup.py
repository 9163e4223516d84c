"""Waiting for a node's first message at start-up, robust to a connection that drops as it is made (ROS-free).

Why not rospy.wait_for_message: it subscribes once and waits forever. On 2026-12-17 one run in 34 stalled at
start-up because the TCPROS connection to the learner's feature graphs closed 4 ms after it opened; rospy does not
reconnect a subscription whose publisher closed it, so the demonstrator waited for the whole run. Subscribing
again asks the master for the publishers again and opens a new connection."""
import time
from typing import Callable


class StartupTimeout(RuntimeError):
    """No message came within the start-up timeout, however often the subscription was renewed."""


def wait_for_first(subscribe: Callable[[Callable[[object], None]], Callable[[], None]], what: str,
                   retry_s: float, timeout_s: float, warn: Callable[[str], None] = print,
                   is_shutdown: Callable[[], bool] = lambda: False, clock: Callable[[], float] = time.monotonic,
                   poll_s: float = 0.05):
    """Returns the first message of a subscription.

    `subscribe(callback)` starts a subscription that calls `callback(msg)` and returns a function that ends it.
    Without a message for `retry_s` seconds the subscription is ended and started again (with a warning naming
    `what`); after `timeout_s` seconds in all, StartupTimeout. Returns None on shutdown. Times are wall seconds:
    start-up is about processes coming up, not about simulated time."""
    if retry_s <= 0 or timeout_s <= 0:
        raise ValueError(f'waiting for {what}: retry_s and timeout_s must be > 0 s (got {retry_s}, {timeout_s})')
    received = []
    start = clock()
    attempt = 0
    while not is_shutdown():
        attempt += 1
        unsubscribe = subscribe(received.append)
        try:
            attempt_end = min(clock() + retry_s, start + timeout_s)
            while not received and clock() < attempt_end and not is_shutdown():
                time.sleep(poll_s)
        finally:
            unsubscribe()
        if received:
            return received[0]
        if is_shutdown():
            return None
        waited = clock() - start
        if waited >= timeout_s:
            raise StartupTimeout(f'no message from {what} in {waited:.0f} s (wall) after {attempt} subscriptions: '
                                 f'is its node running? (rostopic info shows its publishers)')
        warn(f'no message from {what} for {waited:.0f} s (wall); subscribing again (attempt {attempt + 1})')
    return None
