#!/usr/bin/python3
"""Zero-copy benchmark: copies per image hop between two nodelets in one manager (expected 0).

Runs launch/zero_copy_wiring.launch with a private master and reads the consumer's CopyStats."""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ros_launch import launched  # noqa: E402
from results_file import merge, metric  # noqa: E402


def measure(seconds: float, verbose: bool):
    import rospy
    from gesture_learning.msg import CopyStats
    with launched('gesture_learning', 'zero_copy_wiring.launch'):
        rospy.init_node('bench_zero_copy', anonymous=True, disable_signals=True)
        last = rospy.wait_for_message('/copy_stats', CopyStats, timeout=30)
        end = time.time() + seconds
        while time.time() < end:
            last = rospy.wait_for_message('/copy_stats', CopyStats, timeout=10)
            if verbose:
                print(f'  {last.topic}: received {last.received}, zero-copy {last.zero_copy}, '
                      f'copies {last.copies}, unknown {last.unknown}', flush=True)
                time.sleep(1.0)
        rospy.signal_shutdown('done')
    return last


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--seconds', type=float, default=5.0)
    ap.add_argument('--print', action='store_true', help='print the counts once a second')
    ap.add_argument('--no-write', action='store_true', help='do not update bench/results.json')
    a = ap.parse_args()
    s = measure(a.seconds, a.print)
    copies_per_hop = s.copies / max(1, s.received)
    print(f'[zero_copy] {s.received} images over one nodelet hop: {s.zero_copy} zero-copy, {s.copies} copies '
          f'-> {copies_per_hop:.3f} copies per hop (expected 0)')
    if not a.no_write:
        merge({'wiring.copies_per_image_hop': metric(
            copies_per_hop, 'copies per image per hop', 'expected 0 (shared_ptr intra-process delivery)',
            images=s.received)})
    return 0 if s.copies == 0 and s.received > 0 else 1


if __name__ == '__main__':
    sys.exit(main())
