"""make test runs on a loopback of its own (scripts/setup/loopback_only.sh): roscpp's servers listen on every
interface, so the suite's ROS nodes must have no interface but lo. Skipped (and so counted) outside make test or
where no network namespace can be made."""
import os
import socket

import pytest


def test_the_suite_has_no_interface_but_the_loopback():
    where = os.environ.get('GL_IN_LOOPBACK_NS')
    if where != '1':
        pytest.skip(f'not in a loopback-only namespace (GL_IN_LOOPBACK_NS={where!r}: '
                    'run through make test, as root, to check it)')
    assert [name for _, name in socket.if_nameindex()] == ['lo']
