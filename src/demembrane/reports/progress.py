"""The progress bar of the report commands (`analyze`, `reproduce`): tqdm on stderr when
asked for, nothing otherwise."""

from __future__ import annotations

import sys


class Progress:
    """A bar of `total` steps named `desc`, shown only when `show` is true."""

    def __init__(self, total: int, desc: str, show: bool = True):
        self.bar = None
        if show:
            from tqdm import tqdm

            self.bar = tqdm(total=total, desc=desc, file=sys.stderr, leave=False)

    def step(self, name: str | None = None, done: bool = True) -> None:
        """Show `name` as the step in progress; count one step as done if `done`."""
        if self.bar is None:
            return
        if name is not None:
            self.bar.set_postfix_str(name)
        if done:
            self.bar.update()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
