"""The demonstrator's start-up wait: a subscription whose connection dropped is renewed, and it gives up clearly."""
import pytest

from gesture_learning.experiment.startup import StartupTimeout, wait_for_first


class FakeClock:
    """Advances by each sleep the wait takes (it polls), so the test runs without waiting."""
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        self.now += 0.05
        return self.now


class DroppingTopic:
    """A topic whose first `dropped` subscriptions never receive anything (their connection closed at once)."""
    def __init__(self, dropped):
        self.dropped = dropped
        self.subscriptions = 0
        self.active = 0

    def subscribe(self, callback):
        self.subscriptions += 1
        self.active += 1
        if self.subscriptions > self.dropped:
            callback(f'message to subscription {self.subscriptions}')

        def unsubscribe():
            self.active -= 1
        return unsubscribe


def test_first_message_of_a_healthy_topic():
    topic = DroppingTopic(dropped=0)
    assert wait_for_first(topic.subscribe, 'x', 5.0, 60.0, clock=FakeClock(), poll_s=0) == 'message to subscription 1'
    assert topic.active == 0


def test_a_dropped_subscription_is_renewed_with_a_warning():
    topic, warnings = DroppingTopic(dropped=2), []
    msg = wait_for_first(topic.subscribe, 'perception (/learner/features)', 5.0, 60.0, warn=warnings.append,
                         clock=FakeClock(), poll_s=0)
    assert msg == 'message to subscription 3'
    assert len(warnings) == 2 and all('/learner/features' in w for w in warnings)
    assert topic.active == 0                      # every subscription was ended


def test_a_silent_topic_times_out_naming_it():
    topic = DroppingTopic(dropped=10 ** 6)
    with pytest.raises(StartupTimeout, match=r'perception \(/learner/features\) in \d+ s .* 4 subscriptions'):
        wait_for_first(topic.subscribe, 'perception (/learner/features)', 5.0, 20.0, warn=lambda _: None,
                       clock=FakeClock(), poll_s=0)
    assert topic.active == 0


def test_shutdown_ends_the_wait_without_an_error():
    topic = DroppingTopic(dropped=10 ** 6)
    assert wait_for_first(topic.subscribe, 'x', 5.0, 60.0, is_shutdown=lambda: topic.subscriptions >= 2,
                          warn=lambda _: None, clock=FakeClock(), poll_s=0) is None


def test_bad_timeouts_are_refused():
    with pytest.raises(ValueError, match='retry_s and timeout_s'):
        wait_for_first(DroppingTopic(0).subscribe, 'x', 0.0, 60.0)
