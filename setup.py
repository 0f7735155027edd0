"""Python package set-up for catkin (catkin_python_setup)."""
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=[
        'op3_manager',
        'op3_manager.robot',
        'op3_manager.hardware',
        'op3_manager.framework',
        'op3_manager.modules',
        'op3_manager.ros',
        'op3_manager.tools',
        'op3_manager.evaluation',
    ],
    package_dir={'': '.'},
))
