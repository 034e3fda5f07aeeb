"""Progress of long work in named stages.

On a terminal a tqdm bar (text, so a notebook needs no ipywidgets); without one,
nothing, or with ``verbose`` one line per stage on standard error, so a log
shows where a long run is (``exopin reproduce -v``).
"""

from __future__ import annotations

import sys

from tqdm.std import tqdm


class Stages:
    """``total`` stages of a piece of work called ``desc``.

    Args:
        progress: True: a bar; False: nothing (``-q``); None: a bar only on a terminal.
        verbose: without a bar, print ``desc: i/total label`` to stderr per stage.
    """

    def __init__(self, total: int, desc: str, *, progress: bool | None = None, verbose: bool = False,
                 unit: str = "step") -> None:
        stream = sys.stderr
        try:
            tty = stream.isatty()
        except (AttributeError, ValueError):
            tty = False
        show_bar = tty if progress is None else bool(progress)
        self.total, self.desc, self.done = int(total), desc, 0
        self.lines = bool(verbose) and not show_bar and progress is not False
        self.bar = tqdm(total=total, desc=desc, unit=unit, disable=not show_bar, file=stream)

    def update(self, label: str = "") -> None:
        """One stage done (``label``: what it was)."""
        self.done += 1
        if label:
            self.bar.set_postfix_str(label, refresh=False)
        self.bar.update(1)
        if self.lines:
            print(f"{self.desc}: {self.done}/{self.total}" + (f" {label}" if label else ""), file=sys.stderr,
                  flush=True)

    def close(self) -> None:
        self.bar.close()

    def __enter__(self) -> Stages:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
