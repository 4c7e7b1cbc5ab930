#!/usr/bin/env python3
"""Runs the unittest modules test/test_*.py and writes a JUnit XML file (for catkin_test_results).

  run_unittests.py [--xml FILE] [--pattern 'test_*.py']
Exit status 1 when a test fails or errors (skips do not fail).
"""
import argparse
import os
import sys
import time
import unittest
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), 'src'))
sys.path.insert(0, HERE)


class _Result(unittest.TextTestResult):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.records = []
        self._start = 0.0

    def startTest(self, test):
        self._start = time.time()
        super().startTest(test)

    def _record(self, test, kind, text=''):
        self.records.append((test, kind, text, time.time() - self._start))

    def addSuccess(self, test):
        super().addSuccess(test)
        self._record(test, 'ok')

    def addFailure(self, test, err):
        super().addFailure(test, err)
        self._record(test, 'failure', self._exc_info_to_string(err, test))

    def addError(self, test, err):
        super().addError(test, err)
        self._record(test, 'error', self._exc_info_to_string(err, test))

    def addSkip(self, test, reason):
        super().addSkip(test, reason)
        self._record(test, 'skipped', reason)

    def addExpectedFailure(self, test, err):
        super().addExpectedFailure(test, err)
        self._record(test, 'ok')

    def addUnexpectedSuccess(self, test):
        super().addUnexpectedSuccess(test)
        self._record(test, 'failure', 'unexpected success')


def write_junit(path, records, elapsed, suite_name='monitor_eval'):
    suite = ET.Element('testsuite', name=suite_name, tests=str(len(records)),
                       failures=str(sum(1 for r in records if r[1] == 'failure')),
                       errors=str(sum(1 for r in records if r[1] == 'error')),
                       skipped=str(sum(1 for r in records if r[1] == 'skipped')),
                       time='%.3f' % elapsed)
    for test, kind, text, seconds in records:
        test_id = test.id()
        classname, _, name = test_id.rpartition('.')
        case = ET.SubElement(suite, 'testcase', classname=classname, name=name,
                             time='%.3f' % seconds)
        if kind in ('failure', 'error', 'skipped'):
            child = ET.SubElement(case, kind, message=text.strip().splitlines()[-1] if text else '')
            child.text = text
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + '.tmp'
    root = ET.Element('testsuites')
    root.append(suite)
    ET.ElementTree(root).write(tmp, encoding='utf-8', xml_declaration=True)
    os.replace(tmp, path)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('--xml', help='JUnit XML output file')
    parser.add_argument('--pattern', default='test_*.py')
    parser.add_argument('--dir', default=HERE, help='folder of the test modules (default: this one)')
    parser.add_argument('--suite', default='monitor_eval', help='test suite name in the XML')
    args = parser.parse_args()
    test_dir = os.path.realpath(args.dir)
    sys.path.insert(0, test_dir)
    sys.path.insert(0, os.path.join(os.path.dirname(test_dir), 'src'))  # the tested package
    suite = unittest.defaultTestLoader.discover(test_dir, pattern=args.pattern,
                                                top_level_dir=test_dir)
    start = time.time()
    result = unittest.TextTestRunner(resultclass=_Result, verbosity=2).run(suite)
    if args.xml:
        write_junit(args.xml, result.records, time.time() - start, args.suite)
    return 0 if result.wasSuccessful() else 1


if __name__ == '__main__':
    sys.exit(main())
