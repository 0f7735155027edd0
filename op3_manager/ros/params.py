"""Configuration for the nodes: the package's YAML files, overridden by what the launch file
loaded as ROS parameters and by the node's own private arguments."""
import rospy

from op3_manager import config as cfg


def load_section(file_name, section, param_name):
    """config/<file>'s top-level ``section``, deep-merged with the ROS parameter ``param_name``
    (a dict) when the launch file set one."""
    base = cfg.load_yaml(file_name)
    data = base.get(section, {})
    if rospy.has_param(param_name):
        override = rospy.get_param(param_name)
        if isinstance(override, dict):
            data = cfg.merged(data, override)
    return data


def private(name, default):
    """A private parameter (~name) or its default."""
    return rospy.get_param('~' + name, default)
