"""Sum the JUnit results of one test run and print the closing line.

pytest writes ``pytest.xml``; each rostest suite writes ``op3_manager/rostest-<suite>.xml``
(its test cases aggregated from the test nodes). Exit code 1 when anything failed or errored,
or when no test ran at all. Suites named after the folder died without results: each one failure.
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


def rostest_counts(summary_path):
    """Counts of one rostest suite: each test node's own cases (rosunit-<test>.xml beside it);
    a node whose summary case failed without failing cases of its own (it crashed, timed out
    or wrote nothing) adds one failure."""
    folder = os.path.dirname(summary_path)
    totals = [0, 0, 0]
    for case in ET.parse(summary_path).getroot().iter('testcase'):
        name = case.get('name', '')
        name = name[len('test'):] if name.startswith('test') else name
        node_file = os.path.join(folder, 'rosunit-%s.xml' % name)
        node = suite_counts(node_file) if os.path.exists(node_file) else (0, 0, 0)
        summary_failed = case.find('failure') is not None or case.find('error') is not None
        for i, n in enumerate(node):
            totals[i] += n
        if summary_failed and node[1] == 0:
            totals[1] += 1
    return totals


def main(results_dir, broken_suites):
    pytest_file = os.path.join(results_dir, 'pytest.xml')
    totals = list(suite_counts(pytest_file)) if os.path.exists(pytest_file) else [0, 0, 0]
    for path in sorted(glob.glob(os.path.join(results_dir, '**', 'rostest-*.xml'), recursive=True)):
        for i, n in enumerate(rostest_counts(path)):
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
    sys.exit(main(sys.argv[1], sys.argv[2:]))
