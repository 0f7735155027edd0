# A wrench applied to the simulated OP3 (/op3/sim/pushes): what /op3/sim/apply_body_wrench was
# asked and accepted. header.stamp: when it starts (robot time); header.frame_id: the axes of the
# wrench (world or a link).
Header header
string body_name
geometry_msgs/Point reference_point   # in body_name's frame, m
geometry_msgs/Wrench wrench           # N, N.m
duration duration
float64 impulse                       # N.s: |force| x duration
