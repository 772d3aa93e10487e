"""The progress bar of long CLI runs (`fxlab snapshot`, `fxlab sweep`): count, case, elapsed, ETA.

Drawn by tqdm (a well-kept meter with a smoothed rate, so the estimate settles instead of
jumping) on terminals only: a CI log or a pipe gets no carriage returns, just the results.
"""

from __future__ import annotations

import shutil
from typing import Any, TextIO

from tqdm import tqdm

BAR_FORMAT = "[{n_fmt}/{total_fmt}] {desc}  {elapsed} elapsed, ~{remaining} left ({rate_fmt})"


class Progress:
    """Callbacks for the runners (`on_start`, `on_done`); one bar, removed when closed."""

    def __init__(self, total: int, stream: TextIO, jobs: int, unit: str = "case") -> None:
        self.jobs = jobs
        # a terminal that reports 0x0 (a bare pty) would make tqdm draw nothing: fall back to 120x24
        size = shutil.get_terminal_size((120, 24))
        self.bar = tqdm(total=total, file=stream, bar_format=BAR_FORMAT, unit=unit, leave=False,
                        ncols=size.columns, nrows=max(size.lines, 2), smoothing=0.1, mininterval=0.1,
                        desc="estimating")  # fmt: skip

    def started(self, i: int, case: Any) -> None:
        self.bar.set_description_str(case.describe())

    def finished(self, i: int, case: Any, rendered: Any) -> None:
        if self.jobs > 1:  # with several workers the case just done says more than the one started
            self.bar.set_description_str(case.describe(), refresh=False)
        self.bar.update(1)

    def close(self) -> None:
        self.bar.refresh()  # the last count is shown even when it came within tqdm's redraw interval
        self.bar.close()
