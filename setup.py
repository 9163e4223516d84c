# Python package of gesture_learning, installed by catkin_python_setup (do not run directly).
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=[
    'gesture_learning', 'gesture_learning.evolution', 'gesture_learning.learning',
    'gesture_learning.experiment', 'gesture_learning.reports', 'gesture_learning.recognition', 'gesture_learning.ros', 'gesture_learning.vision'],
    package_dir={'': 'src'}))
