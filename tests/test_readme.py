"""The README's code that a user copies runs as written (issue 18: embedding)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

README = Path(__file__).resolve().parents[1] / "README.md"


def _block_after(heading: str) -> str:
    text = README.read_text()
    found = re.search(re.escape(heading) + r".*?```python\n(.*?)```", text, re.DOTALL)
    assert found, f"no python block after {heading!r} in the README"
    return found.group(1)


def test_the_embedding_loop_grasps_without_mujoco() -> None:
    namespace: dict[str, object] = {}
    exec(compile(_block_after("### A whole loop in your stack"), "README.md", "exec"), namespace)
    x, ff, out = namespace["x"], namespace["ff"], namespace["out"]
    # the shipped rules' closing hull holds the object within 1 cm of x* (as `fingerflow reach`),
    # the fingers closed: 7.0 mm and 0.92 with the robot's own power grasp (0.13.0, 0.14.0; 7.8 mm and
    # 0.90 with 0.12.0's deeper one): a grasp that grips by pressing closes into the object's
    # place, so the closed hull stops the object short of x*
    assert np.linalg.norm(np.asarray(x) - ff.attractor) < 1e-2  # type: ignore[attr-defined]
    assert out.closing > 0.9  # type: ignore[attr-defined]
