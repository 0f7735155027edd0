#!/usr/bin/env python3
"""Before the catkin build: does every dependency that package.xml names resolve on this machine?

Reads package.xml and scripts/ros-dependencies.txt (what each dependency must leave on the
machine and the Debian package that provides it). Prints one line per dependency that does not
resolve, naming the file or module that is missing and the Debian package to install, and exits 1;
exits 0 when all resolve. Standard library only: it runs on /usr/bin/python3 before the venv.
Usage: check_ros_deps.py [--pip-only PYTHON]  (--pip-only: check the pip kind with that interpreter)
"""
import glob
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEPENDENCY_TAGS = ('buildtool_depend', 'build_depend', 'depend', 'exec_depend', 'test_depend')


def package_dependencies(path):
    """Every dependency named in package.xml, in order, once each."""
    names = []
    for tag in DEPENDENCY_TAGS:
        for element in ET.parse(path).getroot().findall(tag):
            if element.text and element.text.strip() not in names:
                names.append(element.text.strip())
    return names


def requirements(path):
    """(name, kind, debian package, module) rows of ros-dependencies.txt."""
    rows = []
    with open(path) as f:
        for line in f:
            fields = line.split('#', 1)[0].split()
            if fields:
                name, kind, debian = fields[:3]
                rows.append((name, kind, debian, fields[3] if len(fields) > 3 else name))
    return rows


def importable(python, module):
    return subprocess.run([python, '-c', 'import %s' % module], stdout=subprocess.DEVNULL,
                          stderr=subprocess.DEVNULL).returncode == 0


def problem(name, kind, debian, module, python):
    """None if the requirement holds, else what is missing."""
    share = os.path.join('/usr/share', name)
    if kind == 'package' and not os.path.isfile(os.path.join(share, 'package.xml')):
        return '%s/package.xml is missing' % share
    if kind == 'msg' and not glob.glob(os.path.join(share, 'msg', '*.msg')):
        return 'its .msg definitions (%s/msg) are missing' % share
    if kind in ('python', 'pip') and not importable(python, module):
        return '`import %s` fails in %s' % (module, python)
    if kind == 'command' and shutil.which(module) is None:
        return 'the command %s is not on PATH' % module
    return None


def main(argv):
    pip_python = argv[argv.index('--pip-only') + 1] if '--pip-only' in argv else None
    rows = requirements(os.path.join(ROOT, 'scripts', 'ros-dependencies.txt'))
    known = {r[0] for r in rows}
    failures = ['package.xml names %s, which scripts/ros-dependencies.txt does not describe' % n
                for n in package_dependencies(os.path.join(ROOT, 'package.xml')) if n not in known]
    for name, kind, debian, module in rows:
        if (kind == 'pip') != (pip_python is not None):
            continue
        missing = problem(name, kind, debian, module, pip_python or '/usr/bin/python3')
        if missing:
            provider = ('pip install -r requirements.txt provides it' if kind == 'pip'
                        else 'the Debian package %s provides it (scripts/apt-packages.txt)' % debian)
            failures.append('the dependency %s does not resolve: %s; %s' % (name, missing, provider))
    for line in failures:
        print('setup: ' + line, file=sys.stderr)
    return 1 if failures else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
