"""The package's layout: config and launch files parse, messages are generated."""
import glob
import os
import xml.etree.ElementTree as ET

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_generated_messages_import_next_to_the_package():
    from op3_manager.msg import JointCtrlModule, StatusMsg, SyncWriteItem, WriteControlTable
    from op3_manager.srv import GetJointModule, LoadOffset, SetJointModule, SetModule
    assert StatusMsg.STATUS_ERROR == 3
    assert JointCtrlModule().__slots__ == ['joint_name', 'module_name']
    assert SyncWriteItem().__slots__ == ['item_name', 'joint_name', 'value']
    assert WriteControlTable().__slots__ == ['joint_name', 'start_item_name', 'data_length', 'data']
    assert GetJointModule._response_class().__slots__ == ['joint_name', 'module_name']
    for srv in (SetJointModule, SetModule, LoadOffset):
        assert srv._response_class().__slots__ == ['result']


def test_every_yaml_and_launch_file_parses():
    for path in glob.glob(os.path.join(ROOT, 'config', '*.yaml')):
        with open(path) as f:
            assert isinstance(yaml.safe_load(f), dict), path
    for path in glob.glob(os.path.join(ROOT, 'launch', '*.launch')) + glob.glob(os.path.join(ROOT, 'test', 'ros', '*.test')):
        assert ET.parse(path).getroot().tag == 'launch', path
