"""The committed urdf/nao.urdf is exactly what the generator writes (so an edit of one without the other fails)."""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, 'src'))

from gesture_learning.sim.nao_urdf import nao_urdf  # noqa: E402


def test_committed_urdf_is_the_generated_one():
    with open(os.path.join(ROOT, 'urdf', 'nao.urdf')) as f:
        assert f.read() == nao_urdf()


def test_urdf_has_the_nao_v5_joints_and_the_leds():
    text = nao_urdf()
    for joint in ['HeadYaw', 'HeadPitch', 'LShoulderPitch', 'LShoulderRoll', 'LElbowYaw', 'LElbowRoll', 'LWristYaw',
                  'LHand', 'RShoulderPitch', 'RShoulderRoll', 'RElbowYaw', 'RElbowRoll', 'RWristYaw', 'RHand']:
        assert f'<joint name="{joint}"' in text, joint
    # REP 120 frames; the simulator's planar base (base_x, base_y, base_yaw) is its own, not the robot's
    assert '<joint name="base_link_fixedjoint" type="fixed"><parent link="base_link"/><child link="torso"/>' in text
    assert '<parent link="base_footprint"/><child link="base_link"/>' in text
    for name in ['odom', 'base_x', 'base_y', 'base_yaw']:
        assert f'name="{name}"' not in text, name
    for led in ['led_eye_l', 'led_eye_r', 'led_chest']:
        assert f'name="{led}"' in text, led
