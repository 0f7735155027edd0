"""``rosrun op3_manager walk_to X Y YAW_DEG``: send a WalkTo goal, print its progress and the
outcome. X, Y in metres and YAW_DEG in degrees, in ``odom`` (default) or relative to the feet
with ``--relative`` (frame ``base_footprint``); ``--sit`` sits down at the end. Exit status 0
when the goal is reached, 1 when it failed or was cancelled, 2 for a bad command line."""
import argparse
import math
import sys
import threading

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from geometry_msgs.msg import PoseStamped

from op3_manager.msg import WalkToAction, WalkToGoal


def goal_message(x, y, yaw_deg, relative, sit):
    goal = WalkToGoal()
    pose = PoseStamped()
    pose.header.frame_id = 'base_footprint' if relative else 'odom'
    pose.header.stamp = rospy.Time.now()
    pose.pose.position.x, pose.pose.position.y = x, y
    half = math.radians(yaw_deg) / 2.0
    pose.pose.orientation.z, pose.pose.orientation.w = math.sin(half), math.cos(half)
    goal.target_pose, goal.sit_at_end = pose, sit
    return goal


GOAL_STATES = {value: name for name, value in vars(GoalStatus).items() if name.isupper() and isinstance(value, int)}


def within_wall_seconds(wait, seconds):
    """True once ``wait()`` (a blocking call that returns True when what it waits for came) has
    returned True within ``seconds`` of wall-clock time. actionlib's own timeouts are in ROS time:
    on simulated time that runs faster than the wall, or has not started, they are not what a
    person waiting at a terminal means."""
    done = threading.Event()

    def run():
        if wait():
            done.set()
    threading.Thread(target=run, daemon=True).start()
    return done.wait(seconds)


def wait_for_server(client, seconds):
    """True once the client sees its server, within ``seconds`` of wall-clock time."""
    return within_wall_seconds(client.wait_for_server, seconds)


def wait_for_result(client, seconds):
    """True once the goal is done, within ``seconds`` of wall-clock time (0: no bound)."""
    if seconds <= 0.0:
        client.wait_for_result()     # until done, or ROS shuts down (then get_result says so)
        return True
    return within_wall_seconds(client.wait_for_result, seconds)


def main(argv=None):
    argv = rospy.myargv(sys.argv if argv is None else argv)[1:]
    parser = argparse.ArgumentParser(prog='walk_to', description='Walk the OP3 to a pose (WalkTo action).')
    parser.add_argument('x', type=float, help='m')
    parser.add_argument('y', type=float, help='m')
    parser.add_argument('yaw_deg', type=float, help='degrees')
    parser.add_argument('--relative', action='store_true', help='relative to the feet (base_footprint), not odom')
    parser.add_argument('--sit', action='store_true', help='sit down at the end')
    parser.add_argument('--action', default='/op3/walk_to', help='the action server (default /op3/walk_to)')
    parser.add_argument('--timeout', type=float, default=30.0, help='s of wall-clock time to wait for the server')
    parser.add_argument('--result-timeout', type=float, default=0.0,
                        help='s of wall-clock time to wait for the result, then cancel and say where the goal '
                             'stood (0: wait as long as the walk takes)')
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return 2 if exc.code else 0
    rospy.init_node('walk_to', anonymous=True)
    client = actionlib.SimpleActionClient(args.action, WalkToAction)
    if not wait_for_server(client, args.timeout):
        print('walk_to: no action server at %s after %.0f s' % (args.action, args.timeout))
        return 1

    def feedback(fb):
        print('walk_to: %-8s steps %3d done, %3d to go, %.3f m left' % (fb.state, fb.steps_done, fb.steps_remaining,
                                                                         fb.distance_left))
    client.send_goal(goal_message(args.x, args.y, args.yaw_deg, args.relative, args.sit), feedback_cb=feedback)
    try:
        if not wait_for_result(client, args.result_timeout):
            print('walk_to: no result after %.0f s; the goal is %s (%s); cancelling it'
                  % (args.result_timeout, GOAL_STATES.get(client.get_state(), client.get_state()),
                     client.get_goal_status_text() or 'no status text'))
            client.cancel_goal()
            wait_for_result(client, 10.0)   # the cancel delivered and answered before the process ends
            return 1
    except (KeyboardInterrupt, rospy.ROSInterruptException):
        client.cancel_goal()
        client.wait_for_result(rospy.Duration(10.0))
    result = client.get_result()
    if result is None:
        print('walk_to: no result (%s)' % client.get_goal_status_text())
        return 1
    print('walk_to: %s%s; final (%.3f, %.3f, %.1f deg) in odom, %.1f mm and %.2f deg from the goal, %d steps'
          % ('reached' if result.success else 'not reached', (': ' + result.reason) if result.reason else '',
             result.final_pose.x, result.final_pose.y, math.degrees(result.final_pose.theta),
             1e3 * result.position_error, math.degrees(result.yaw_error), result.steps))
    return 0 if result.success else 1
