"""Locate robot data installed with example-robot-data and zmpq itself.

example-robot-data ships URDF and SRDF files under
``site-packages/cmeel.prefix/share/example-robot-data/robots``. URDFs refer to
meshes as ``package://example-robot-data/robots/...``; this module resolves such
URIs to files without any environment variable.
"""

from __future__ import annotations

import sysconfig
from functools import cache
from pathlib import Path

from zmpq.exceptions import RobotDescriptionError

PACKAGE_PREFIX = "package://"
ERD_SCHEME = "example-robot-data:"


@cache
def example_robot_data_dir() -> Path:
    """Directory that holds example-robot-data's ``robots/`` folder.

    Returns:
        The ``share/example-robot-data`` directory of the installed package.

    Raises:
        RobotDescriptionError: If example-robot-data is not installed.
    """
    candidates = []
    for key in ("purelib", "platlib"):
        site = Path(sysconfig.get_paths()[key])
        candidates.append(site / "cmeel.prefix" / "share" / "example-robot-data")
    for candidate in candidates:
        if (candidate / "robots").is_dir():
            return candidate
    raise RobotDescriptionError(
        "example-robot-data",
        "not installed; looked in " + ", ".join(str(c) for c in candidates),
    )


def share_dir() -> Path:
    """Directory that contains ``example-robot-data/`` (a ROS package path)."""
    return example_robot_data_dir().parent


def resolve_path(reference: str, relative_to: Path) -> Path:
    """Resolve a path written in a robot TOML file.

    Args:
        reference: ``example-robot-data:robots/...`` for a file of
            example-robot-data, ``package://pkg/...`` for a ROS package path
            below the share directory, an absolute path, or a path relative to
            ``relative_to``.
        relative_to: Directory of the TOML file.

    Returns:
        The absolute path (not checked for existence).
    """
    if reference.startswith(ERD_SCHEME):
        return example_robot_data_dir() / reference[len(ERD_SCHEME) :].lstrip("/")
    if reference.startswith(PACKAGE_PREFIX):
        return resolve_package_uri(reference)
    path = Path(reference)
    return path if path.is_absolute() else (relative_to / path).resolve()


def resolve_package_uri(uri: str) -> Path:
    """Turn ``package://example-robot-data/robots/x.stl`` into an absolute path.

    Args:
        uri: A ``package://`` URI as found in URDF mesh tags.

    Returns:
        The absolute path of the file below the installed share directory.

    Raises:
        RobotDescriptionError: If ``uri`` does not start with ``package://``.
    """
    if not uri.startswith(PACKAGE_PREFIX):
        raise RobotDescriptionError(uri, "not a package:// URI")
    return share_dir() / uri[len(PACKAGE_PREFIX) :]


def bundled_robots_dir() -> Path:
    """Directory of the robot TOML files shipped with zmpq (``robots/``)."""
    return Path(__file__).resolve().parent / "robots"
