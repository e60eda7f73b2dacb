"""Option types and checks shared by the commands: bad user input becomes a :class:`UsageError`
(or an argparse error) naming the option, and nothing else does."""

from __future__ import annotations

import argparse
import math
import re
from collections.abc import Callable, Sequence
from pathlib import Path

DEFAULT_MODEL = "iCubGazeboV2_5"
"""The ``icub-models`` robot every command uses unless ``--model`` says otherwise."""

MAX_SEED = 2**32 - 1
"""Largest ``--seed`` (seeds are 0 to 2**32 - 1)."""


class UsageError(Exception):
    """Bad user input: reported on one line that names the option, exit status 2."""


def number(
    lo: float, hi: float, unit: str = "", *, open_lo: bool = False
) -> Callable[[str], float]:
    """An argparse type: a finite number in [lo, hi] (or (lo, hi] with ``open_lo``)."""
    span = f"{'more than ' if open_lo else ''}{lo:g} to {hi:g}{' ' + unit if unit else ''}"

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, {span}, got {text!r}") from None
        inside = (lo < value if open_lo else lo <= value) and value <= hi
        if not math.isfinite(value) or not inside:
            raise argparse.ArgumentTypeError(f"expected {span}, got {text}")
        return value

    parse.__name__ = "number"
    return parse


def integer(lo: int, hi: int) -> Callable[[str], int]:
    """An argparse type: an integer in [lo, hi]."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"expected {lo} to {hi}, got {value}")
        return value

    parse.__name__ = "integer"
    return parse


def add_seed(parser: argparse.ArgumentParser, what: str = "the start-posture noise") -> None:
    """Add ``--seed`` (0 to :data:`MAX_SEED`, default 0) to a command."""
    parser.add_argument("--seed", type=integer(0, MAX_SEED), default=0,
                        help=f"seed of {what}, 0 to {MAX_SEED} (default 0)")  # fmt: skip


def name(known: Sequence[str]) -> Callable[[str], str]:
    """An argparse type: one of ``known`` (underscore names), written with hyphens or
    underscores (``all-fours`` or ``all_fours``)."""

    def parse(text: str) -> str:
        value = text.strip().replace("-", "_")
        if value not in known:
            shown = ", ".join(k.replace("_", "-") for k in known)
            raise argparse.ArgumentTypeError(f"expected one of {shown}, got {text!r}")
        return value

    parse.__name__ = "name"
    return parse


def hyphenated(names: Sequence[str]) -> str:
    """``a_b, c_d`` -> ``a-b, c-d`` (how the help writes names)."""
    return ", ".join(n.replace("_", "-") for n in names)


def robot_models() -> list[str]:
    """``icub-models`` robots a command can load (those named iCub...: the full humanoids)."""
    import icub_models

    return sorted(n for n in icub_models.get_robot_names() if n.startswith("iCub"))


def model(text: str) -> str:
    """An argparse type: an ``icub-models`` robot whose URDF has the 32 joints used here."""
    from icub_cpg.robot.icub import urdf_joint_limits

    if text not in robot_models():
        raise argparse.ArgumentTypeError(
            f"expected one of {', '.join(robot_models())}, got {text!r}"
        )
    try:
        urdf_joint_limits(text)
    except ValueError as exc:  # a model without the crawl's joints
        raise argparse.ArgumentTypeError(str(exc).removeprefix("model: ")) from None
    return text


def model_help() -> str:
    """``--model``'s help: the valid names and the default."""
    return f"icub-models robot: {', '.join(robot_models())} (default {DEFAULT_MODEL})"


def output_path(flag: str, value: str | None, suffixes: tuple[str, ...]) -> Path | None:
    """Check an output file name (suffix, existing folder) before a long run starts."""
    if value is None:
        return None
    path = Path(value)
    if path.suffix.lower() not in suffixes:
        raise UsageError(f"{flag}: expected a {' or '.join(suffixes)} file name, got {value!r}")
    if path.parent != Path() and not path.parent.is_dir():
        raise UsageError(f"{flag}: folder {str(path.parent)!r} does not exist")
    return path


def scheduler_address(text: str) -> str:
    """An argparse type: a Dask scheduler address, ``tcp://HOST:PORT`` (or ``tls://``)."""
    m = re.fullmatch(r"(tcp|tls)://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9.-]+):(\d{1,5})", text.strip())
    if m is None or not 0 < int(m.group(3)) < 65536:
        raise argparse.ArgumentTypeError(f"expected tcp://HOST:PORT, got {text!r}")
    return text.strip()


def room_layout(path: str | None, seed: int | None, default_seed: int | None = None):
    """The room of ``--layout path`` or ``--random-layout seed`` (one of them; neither: room
    ``default_seed``, or a UsageError if it is None).  A bad file is a UsageError naming it."""
    from icub_cpg.runs.layout import load_layout, random_layout

    if path is not None and seed is not None:
        raise UsageError("--layout / --random-layout: give one of them, not both")
    if path is not None:
        try:
            return load_layout(path)
        except ValueError as exc:
            raise UsageError(f"--layout {path}: {exc}") from None
    if seed is None and default_seed is None:
        raise UsageError("--layout / --random-layout: give exactly one of them")
    return random_layout(default_seed if seed is None else seed)
