#!/usr/bin/env python3
"""Rewrite requirements.txt from the active .venv: every distribution pip installed, pinned.

Distributions that the ROS wheels carry inside them (the generated message packages' egg-info,
e.g. action_msgs) are not on PyPI and are left out; so are pip, setuptools and wheel.
Usage: .venv/bin/python scripts/freeze_requirements.py
"""
from importlib.metadata import distributions
from pathlib import Path

HEADER = """# Pinned PyPI wheels for the whole project (ROS 2 Jazzy from PyPI, Python 3.11): every
# distribution pip installed, so a fresh .venv is the one CI tested. Regenerate from a working
# .venv with scripts/freeze_requirements.py.
"""


def main() -> None:
    keep = {}
    for dist in distributions():
        if (dist.read_text("INSTALLER") or "").strip() == "pip":
            keep[dist.metadata["Name"].lower()] = f"{dist.metadata['Name']}=={dist.version}"
    lines = [v for k, v in sorted(keep.items()) if k not in {"pip", "setuptools", "wheel"}]
    path = Path(__file__).resolve().parents[1] / "requirements.txt"
    path.write_text(HEADER + "\n".join(lines) + "\n")
    print(f"{path}: {len(lines)} pinned distributions")


if __name__ == "__main__":
    main()
