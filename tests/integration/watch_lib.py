# What the integration tests' python watchers share: the lines of a log in the test's directory, waiting for a
# line (regex search, polled every ms; exits the watcher with a message at the limit), counting lines (regex match).
import re
import sys
import time


class Logs:
    def __init__(self, tmp):
        self.tmp = tmp

    def lines(self, name):
        with open(f"{self.tmp}/{name}") as f:
            return f.read().splitlines()

    def count(self, name, pattern):
        return sum(bool(re.match(pattern, l)) for l in self.lines(name))

    def wait(self, name, pattern, limit_s, after=0):
        t0 = time.monotonic()
        while not any(re.search(pattern, l) for l in self.lines(name)[after:]):
            if time.monotonic() - t0 > limit_s:
                sys.exit(f"FAIL no '{pattern}' in {name} within {limit_s} s")
            time.sleep(0.001)
        return time.monotonic()
