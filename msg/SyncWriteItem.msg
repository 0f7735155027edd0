# Write one control-table item to several joints in one sync-write packet (raw Dynamixel units).
string item_name
string[] joint_name
uint32[] value
