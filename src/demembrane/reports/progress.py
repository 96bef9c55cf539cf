"""Progress bars on stderr (tqdm): `Progress` for the report commands (`analyze`,
`reproduce`), `StagedProgress` for a run in stages (`path`); nothing when not asked for."""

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


class StagedProgress:
    """Bars for a run in stages, as a `progress=` hook: called as ``(stage, done, total)``
    (e.g. `analyses.path.trace_path`), it shows one tqdm bar per stage on stderr, named
    ``desc: stage``.  Nothing when `show` is false, nor when stderr is not a terminal
    (tqdm's ``disable=None``), so piped or captured output stays clean."""

    def __init__(self, desc: str, show: bool = True):
        self.desc, self.show = desc, show
        self.stage = None
        self.bar = None

    def __call__(self, stage: str, done: int, total: int | None) -> None:
        if not self.show:
            return
        if stage != self.stage:
            self.close()
            from tqdm import tqdm

            self.stage = stage
            self.bar = tqdm(
                total=total,
                desc=f"{self.desc}: {stage}",
                file=sys.stderr,
                leave=False,
                disable=None,
            )
        self.bar.update(done - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None
