"""The URDF published as /robot_description for robot_state_publisher and rviz.

KDL (robot_state_publisher's tree) cannot hold a root link with an inertia and says so with a
warning at every start; the transforms and the visuals need no inertia, so the description
published for them is the model's URDF without its root link's <inertial>. The physics and the
manager's own model load urdf/op3.urdf whole.
"""
import xml.etree.ElementTree as ET


def root_link(robot):
    """The name of the link no joint has as its child."""
    children = {j.find('child').get('link') for j in robot.iter('joint')}
    roots = [link.get('name') for link in robot.iter('link') if link.get('name') not in children]
    if len(roots) != 1:
        raise ValueError('the URDF has %d root links (%s), not one' % (len(roots), roots))
    return roots[0]


def description_for_kdl(urdf_text):
    """The URDF text with the root link's <inertial> removed (everything else unchanged)."""
    robot = ET.fromstring(urdf_text)
    name = root_link(robot)
    for link in robot.iter('link'):
        if link.get('name') == name:
            for inertial in link.findall('inertial'):
                link.remove(inertial)
    return ET.tostring(robot, encoding='unicode')
