"""``rosrun op3_manager push FX FY [FZ] [--duration S] [--link NAME]``: one call of
/op3/sim/apply_body_wrench (N, world axes, at the link's centre of mass; default 0.1 s on body_link).
Prints the manager's answer; exits 0 when the push was applied, 1 when it was refused or no
manager answered, 2 for a bad command line."""
import argparse
import sys

import rospy
from geometry_msgs.msg import Point, Vector3, Wrench

from op3_manager.srv import ApplyBodyWrench, ApplyBodyWrenchRequest



def link_com(link):
    """The link's centre of mass in its own frame (m), from the model's URDF; its origin if it has
    no inertia. Raises KeyError for a link the model does not have."""
    from op3_manager.robot.model import RobotModel
    links = {entry.name: entry for entry in RobotModel.load().urdf.links}
    inertial = links[link].inertial
    return tuple(inertial.origin.xyz) if inertial is not None and inertial.origin is not None else (0.0, 0.0, 0.0)


def main(argv=None):
    argv = rospy.myargv(sys.argv if argv is None else argv)[1:]
    parser = argparse.ArgumentParser(prog='push', description='Push the simulated OP3 (ApplyBodyWrench).')
    parser.add_argument('fx', type=float, help='N, world x')
    parser.add_argument('fy', type=float, help='N, world y')
    parser.add_argument('fz', type=float, nargs='?', default=0.0, help='N, world z (default 0)')
    parser.add_argument('--duration', type=float, default=0.1, help='s (default 0.1)')
    parser.add_argument('--link', default='body_link', help='the link pushed (default body_link)')
    parser.add_argument('--torque', type=float, nargs=3, default=(0.0, 0.0, 0.0), metavar=('TX', 'TY', 'TZ'),
                        help='N.m, world axes (default none)')
    parser.add_argument('--service', default='/op3/sim/apply_body_wrench')
    parser.add_argument('--timeout', type=float, default=30.0, help='s of wall-clock time to wait for the service')
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return 2 if exc.code else 0
    rospy.init_node('push', anonymous=True)
    try:
        rospy.wait_for_service(args.service, timeout=args.timeout)
    except rospy.ROSException:
        print('push: no service %s after %.0f s' % (args.service, args.timeout))
        return 1
    try:
        point = link_com(args.link)
    except KeyError:
        point = (0.0, 0.0, 0.0)   # the manager refuses the unknown link, with its reason
    request = ApplyBodyWrenchRequest(body_name=args.link, reference_frame='world', reference_point=Point(*point),
                                     wrench=Wrench(force=Vector3(args.fx, args.fy, args.fz),
                                                   torque=Vector3(*args.torque)),
                                     duration=rospy.Duration.from_sec(args.duration))
    try:
        answer = rospy.ServiceProxy(args.service, ApplyBodyWrench)(request)
    except rospy.ServiceException as exc:
        print('push: the service failed: %s' % exc)
        return 1
    print('push: %s' % answer.status_message)
    return 0 if answer.success else 1
