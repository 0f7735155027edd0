# A status report of the manager or one of its modules (ROBOTIS robotis_controller_msgs/StatusMsg).
uint8 STATUS_UNKNOWN = 0
uint8 STATUS_INFO = 1
uint8 STATUS_WARN = 2
uint8 STATUS_ERROR = 3

Header header
uint8 type
string module_name
string status_msg
