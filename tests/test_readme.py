"""The README's Python examples run as they are, and its quick start names the make targets."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

README = Path(__file__).resolve().parent.parent / "README.md"


def _python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)


def test_the_cpg_example_runs_and_does_what_its_comments_say() -> None:
    blocks = _python_blocks()
    assert len(blocks) == 1
    env: dict[str, object] = {}
    exec(compile(blocks[0], "README.md", "exec"), env)
    x, big = env["x"], env["X"]
    assert np.shape(x) == (4,) and np.shape(big) == (5000, 4)
    # locked in trot: each arm with its diagonal leg, against the other pair
    r = np.corrcoef(big[-2000:].T)[0]
    assert r[3] > 0.99 and r[1] < -0.9 and r[2] < -0.9
    # amplitude sqrt(mu) = 0.2 rad, enlarged by the coupling up to r^2 = m + kappa / (2a)
    amp = 0.5 * (big[-2000:].max(axis=0) - big[-2000:].min(axis=0))
    assert np.all((amp > 0.2) & (amp < np.sqrt(0.04 + 3 / (2 * 50))))


def test_the_quick_start_commands_come_first() -> None:
    text = README.read_text()
    first_block = text.split("```sh\n", 1)[1].split("```", 1)[0]
    assert first_block.startswith("make demo") and "make test" in first_block
    assert text.index("```sh") < text.index("## ")
    assert len(text.split()) <= 1500
