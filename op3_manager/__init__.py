"""op3_manager: an emulated ROBOTIS OP3 hardware manager with motion modules.

The generated ``op3_manager.msg`` and ``op3_manager.srv`` live in catkin's devel space;
``extend_path`` joins them to this source package whichever of the two is found first.
"""
from pkgutil import extend_path

__path__ = extend_path(__path__, __name__)
