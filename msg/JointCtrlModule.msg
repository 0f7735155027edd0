# Which motion module owns each joint (ROBOTIS robotis_controller_msgs/JointCtrlModule).
string[] joint_name
string[] module_name
