# Simulator settings (gesture_learning/Simulator nodelet, render_views, bench/sim.py). Units in brackets. Every key
# with its type, default, unit and range: docs/SIMULATOR.md, Settings (declared in src/sim/config.cpp); a key not
# declared there is refused.
distance: 1.0                 # [m] between the two robots' torsos at the start (thesis: robots face each other)
physics_rate: 120.0           # [Hz] fixed simulation step: joint control, IK, Bullet collision detection
camera_rate: 30.0             # [Hz] of simulated time, both top cameras
image_width: 320              # [px] NAO's usual kQVGA mode
image_height: 240             # [px]
hfov_deg: 60.9                # [deg] NAO top camera horizontal field of view
vfov_deg: 47.6                # [deg] vertical field of view
head_pitch: 0.20              # [rad] both robots look this much down, so the other robot fills the view
start_time: 1.0               # [s] simulated clock at start (ROS time 0 means "unset" to many tools)
real_time_factor: 1.0         # [-] nodelet only: simulated s per wall s; 0 = as fast as possible
seed: 1                       # [-] seed of the domain randomisation (lighting, colours, noise, camera jitter)
randomise: false              # [-] domain randomisation on/off
light_direction_jitter: 0.35  # [rad] max rotation of the light direction
light_intensity_jitter: 0.25  # [-] max relative change of light intensity
colour_jitter: 0.05           # [-] max relative change per colour channel per shape
pixel_noise: 3.0              # [grey levels] pixel noise std (randomise only)
camera_jitter_rotation: 0.004     # [rad] camera pose jitter std per frame (randomise only)
camera_jitter_translation: 0.002  # [m] camera position jitter std per frame (randomise only)
ik_tolerance: 0.01            # [m] IK error above which a waypoint counts as unreachable
tracking_tolerance: 0.02      # [m] effector error at a waypoint's time that still counts as reached
room_half_size: 2.5           # [m] the room is a square of twice this side
room_height: 2.4              # [m]
# [rad] rest posture; every primitive starts and ends here. Joints not listed: 0. Not NAOqi's StandInit (hands
# at (0.12, +-0.125, -0.05) in the torso): from there the thesis' hit waypoints (+0.20 m up, 4 cm back) ask the
# arm to fold tighter than the NAO V5 elbow allows. With the hands in front of the belly, at (0.16, +-0.06, -0.02),
# every thesis waypoint is reachable, 1-3 cm inside the workspace (docs/SIMULATOR.md, "Reachability").
rest_posture:
  LShoulderPitch: 1.024
  LShoulderRoll: -0.127
  LElbowYaw: -1.355
  LElbowRoll: -0.757
  RShoulderPitch: 1.024
  RShoulderRoll: 0.127
  RElbowYaw: 1.355
  RElbowRoll: 0.757
wait_for_consumers: true      # [-] nodelet only: lockstep; a frame is published only once the in-process image consumers
                              #     (perception nodelets) are done with the last one, so load slows the simulation, never drops frames
pipelined: true               # [-] nodelet only, with wait_for_consumers: render frame k+1 while the consumers process
                              #     frame k (one frame of latency, as a real camera has); false: strictly one after the other
consumer_timeout: 1.0         # [s wall] longest wait for one consumer and frame before the simulator moves on (and warns)
