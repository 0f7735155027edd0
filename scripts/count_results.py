"""Sum the JUnit results of one test run and print the closing line.

pytest writes ``pytest.xml`` (and ``pytest-trials.xml``, the push trials run beside it); each
rostest suite writes ``op3_manager/rostest-<suite>.xml``
(its test cases aggregated from the test nodes). Exit code 1 when anything failed or errored,
or when no test ran at all. ``--suite DIR NAME`` prints one suite's counts. Suites named after the
folder died without results: each one failure.
"""
import glob
import os
import sys
import xml.etree.ElementTree as ET


def suite_counts(path):
    """Return (passed, failed, skipped) of one JUnit XML file."""
    root = ET.parse(path).getroot()
    suites = [root] if root.tag == 'testsuite' else root.findall('testsuite')
    passed = failed = skipped = 0
    for suite in suites:
        for case in suite.iter('testcase'):
            if case.find('failure') is not None or case.find('error') is not None:
                failed += 1
            elif case.find('skipped') is not None:
                skipped += 1
            else:
                passed += 1
        # an error outside any test case (a crashed test node, a missing result file)
        if not list(suite.iter('testcase')) and int(suite.get('errors', 0) or 0) + int(suite.get('failures', 0) or 0):
            failed += 1
    return passed, failed, skipped


def node_results(summary_path):
    """(the test node's own results file, whether the suite's summary case failed) of each test
    node of one rostest suite (rosunit-<test>.xml beside the summary)."""
    folder = os.path.dirname(summary_path)
    out = []
    for case in ET.parse(summary_path).getroot().iter('testcase'):
        name = case.get('name', '')
        name = name[len('test'):] if name.startswith('test') else name
        out.append((os.path.join(folder, 'rosunit-%s.xml' % name),
                    case.find('failure') is not None or case.find('error') is not None))
    return out


def rostest_counts(summary_path):
    """Counts of one rostest suite: each test node's own cases; a node whose summary case failed
    without failing cases of its own (it crashed, timed out or wrote nothing) adds one failure."""
    totals = [0, 0, 0]
    for node_file, summary_failed in node_results(summary_path):
        node = suite_counts(node_file) if os.path.exists(node_file) else (0, 0, 0)
        for i, n in enumerate(node):
            totals[i] += n
        if summary_failed and node[1] == 0:
            totals[1] += 1
    return totals


def pytest_files(results_dir):
    """The unit tests' JUnit files (the two processes they run in)."""
    return sorted(glob.glob(os.path.join(results_dir, 'pytest*.xml')))


def summed(counts):
    return tuple(sum(column) for column in zip((0, 0, 0), *counts))


def suite_line(results_dir, name):
    """'N passed[, N skipped]' of one suite (pytest, or a rostest suite by its name)."""
    if name == 'pytest':
        counts = summed(suite_counts(path) for path in pytest_files(results_dir))
    else:
        paths = glob.glob(os.path.join(results_dir, '**', 'rostest-%s.xml' % name), recursive=True)
        counts = rostest_counts(paths[0]) if paths else (0, 0, 0)
    line = '%d passed' % counts[0]
    if counts[2]:
        files = pytest_files(results_dir) if name == 'pytest' else [
            node_file for node_file, _ in node_results(paths[0]) if os.path.exists(node_file)]
        reasons = [skip.get('message', '') for path in files for skip in ET.parse(path).getroot().iter('skipped')]
        line += ', %d skipped: %s' % (counts[2], '; '.join(r.strip() for r in reasons if r.strip()))
    return line


def main(results_dir, broken_suites):
    totals = list(summed(suite_counts(path) for path in pytest_files(results_dir)))
    for path in sorted(glob.glob(os.path.join(results_dir, '**', 'rostest-*.xml'), recursive=True)):
        try:
            counts = rostest_counts(path)
        except ET.ParseError as exc:   # a suite killed while it wrote its results
            print('%s is unreadable (%s): counted as one failure' % (os.path.basename(path), exc))
            counts = (0, 1, 0)
        for i, n in enumerate(counts):
            totals[i] += n
    passed, failed, skipped = totals
    failed += len(broken_suites)
    for name in broken_suites:
        print('suite %s wrote no results: counted as failed' % name)
    line = '%d passed, %d failed' % (passed, failed)
    if skipped:
        line += ', %d skipped' % skipped
    print(line)
    return 1 if failed or passed == 0 else 0


if __name__ == '__main__':
    if sys.argv[1] == '--suite':   # one suite's counts, for its line in the test command's output
        print(suite_line(sys.argv[2], sys.argv[3]))
        sys.exit(0)
    sys.exit(main(sys.argv[1], sys.argv[2:]))
