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
    launch_files = glob.glob(os.path.join(ROOT, 'launch', '*.launch'))
    for path in launch_files + glob.glob(os.path.join(ROOT, 'test', 'ros', '*.test')):
        assert ET.parse(path).getroot().tag == 'launch', path


def _dependency_checker():
    import importlib.util
    spec = importlib.util.spec_from_file_location('check_ros_deps', os.path.join(ROOT, 'scripts', 'check_ros_deps.py'))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_every_ros_dependency_has_its_debian_package_in_the_apt_list():
    checker = _dependency_checker()
    rows = checker.requirements(os.path.join(ROOT, 'scripts', 'ros-dependencies.txt'))
    described = {r[0] for r in rows}
    assert set(checker.package_dependencies(os.path.join(ROOT, 'package.xml'))) <= described
    with open(os.path.join(ROOT, 'scripts', 'apt-packages.txt')) as f:
        apt = {line.strip() for line in f if line.strip() and not line.startswith('#')}
    assert {debian for _, kind, debian, _ in rows if kind != 'pip'} - apt == set()


def test_the_dependency_check_names_what_is_missing_and_its_debian_package():
    checker = _dependency_checker()
    assert checker.problem('no_such_msgs', 'msg', 'ros-no-such-msgs', 'no_such_msgs', '/usr/bin/python3') == \
        'its .msg definitions (/usr/share/no_such_msgs/msg) are missing'
    assert 'import no_such_module' in checker.problem('x', 'python', 'python3-x', 'no_such_module', '/usr/bin/python3')
    assert checker.problem('x', 'command', 'x', 'no-such-command-here', '') == \
        'the command no-such-command-here is not on PATH'
    assert checker.main([]) == 0   # this machine has everything package.xml names


def test_the_readme_is_short_and_its_links_exist():
    with open(os.path.join(ROOT, 'README.md')) as f:
        text = f.read()
    assert len(text.splitlines()) <= 150
    for link in ('docs/interface.md', 'docs/architecture.md', 'docs/walking.md', 'docs/testing.md',
                 'docs/measurements.md', 'docs/design-notes.md', 'CHANGELOG.md'):
        assert link in text and os.path.exists(os.path.join(ROOT, link)), link


def test_make_bench_can_write_its_figures_into_the_measurements():
    with open(os.path.join(ROOT, 'docs', 'measurements.md')) as f:
        text = f.read()
    import importlib.util
    spec = importlib.util.spec_from_file_location('write_measurements',
                                                  os.path.join(ROOT, 'scripts', 'write_measurements.py'))
    writer = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(writer)
    assert writer.BEGIN in text and writer.END in text
    rows = dict(writer._flatten({'a': {'b': 1.234567, 'trials': [1]}, 'cases': [{'case': 'x', 'v': 2}]}))
    assert rows == {'a.b': 1.234567, 'cases[x].case': 'x', 'cases[x].v': 2}
