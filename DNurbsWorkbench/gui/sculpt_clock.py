# SPDX-License-Identifier: GPL-3.0-or-later
"""Frames per second of the sculpt mode, over a sliding window of wall-clock time."""

import time


class FrameClock:
    """Counts frames; ``fps()`` is their rate over the last ``window`` seconds."""

    def __init__(self, window=1.0):
        self.window = window
        self.times = []

    def tick(self, now=None):
        now = time.perf_counter() if now is None else now
        self.times.append(now)
        while now - self.times[0] > self.window:
            self.times.pop(0)

    def fps(self):
        if len(self.times) < 2 or self.times[-1] == self.times[0]:
            return 0.0
        return (len(self.times) - 1) / (self.times[-1] - self.times[0])

    def reset(self):
        self.times = []
