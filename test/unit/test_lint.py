"""The project's linter: ruff (pinned in requirements.txt) with ruff.toml, over the whole tree."""
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_ruff_finds_nothing():
    run = subprocess.run([sys.executable, '-m', 'ruff', 'check', '--no-cache', ROOT], cwd=ROOT,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert run.returncode == 0, run.stdout
