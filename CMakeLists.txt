cmake_minimum_required(VERSION 3.0.2)
project(op3_manager)

find_package(catkin REQUIRED COMPONENTS
  message_generation
  std_msgs
  sensor_msgs
  geometry_msgs
  actionlib_msgs
)

catkin_python_setup()

add_message_files(FILES
  JointCtrlModule.msg
  StatusMsg.msg
  SyncWriteItem.msg
  WriteControlTable.msg
  Push.msg
  WalkingParam.msg
)

add_service_files(FILES
  GetJointModule.srv
  SetJointModule.srv
  SetModule.srv
  LoadOffset.srv
  ApplyBodyWrench.srv
  GetWalkingParam.srv
)

add_action_files(FILES
  WalkTo.action
)

generate_messages(DEPENDENCIES std_msgs sensor_msgs geometry_msgs actionlib_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs sensor_msgs geometry_msgs actionlib_msgs)

file(GLOB OP3_NODE_SCRIPTS ${PROJECT_SOURCE_DIR}/nodes/*)
file(GLOB OP3_TEST_NODES ${PROJECT_SOURCE_DIR}/test/ros/*.py)
catkin_install_python(PROGRAMS ${OP3_NODE_SCRIPTS}
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# rostest nodes get the same interpreter-fixed relays in devel space (not installed).
catkin_install_python(PROGRAMS ${OP3_TEST_NODES}
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}/test_nodes)

install(DIRECTORY launch config urdf rviz
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB OP3_ROSTESTS RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/test/ros/*.test)
  foreach(suite ${OP3_ROSTESTS})
    add_rostest(${suite})
  endforeach()
endif()
