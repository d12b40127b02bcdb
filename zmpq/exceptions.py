"""Exceptions raised by zmpq.

Every error that zmpq raises on purpose derives from :class:`ZmpqError`, so a
controller can catch the library's errors in one place. Subclasses carry the
data a caller needs to react (the bad value, the valid choices, the offending
frame name). Errors from backends (Pinocchio, qpsolvers, openpyxl) are re-raised
as zmpq errors with ``raise ... from err``.
"""

from __future__ import annotations

from collections.abc import Iterable


class ZmpqError(Exception):
    """Base class of every error raised by zmpq."""


class InvalidInputError(ZmpqError, ValueError):
    """An array argument has the wrong shape or holds NaN or infinite values.

    Attributes:
        name: Name of the argument.
        value: The offending value, as given.
    """

    def __init__(self, name: str, value: object, reason: str) -> None:
        self.name = name
        self.value = value
        super().__init__(f"`{name}` {reason} (got {value!r})")


class InvalidParameterError(ZmpqError, ValueError):
    """A scalar parameter is outside its valid range or set of choices.

    Attributes:
        name: Name of the parameter.
        value: The offending value.
        valid: Human-readable description of the valid values.
    """

    def __init__(self, name: str, value: object, valid: str) -> None:
        self.name = name
        self.value = value
        self.valid = valid
        super().__init__(f"`{name}` must be {valid} (got {value!r})")


class UnknownChoiceError(ZmpqError, ValueError):
    """A name is not among the known choices (robot, solver, scenario...).

    Attributes:
        kind: What was looked up, e.g. ``"robot"``.
        value: The unknown name.
        choices: The valid names.
    """

    def __init__(self, kind: str, value: object, choices: Iterable[str]) -> None:
        self.kind = kind
        self.value = value
        self.choices = tuple(sorted(choices))
        listed = ", ".join(self.choices) if self.choices else "(none)"
        super().__init__(f"unknown {kind} {value!r}; known: {listed}")


class RobotDescriptionError(ZmpqError):
    """A robot description (TOML file, URDF, SRDF) is missing or malformed.

    Attributes:
        source: Path or name of the description at fault.
    """

    def __init__(self, source: object, message: str) -> None:
        self.source = source
        super().__init__(f"{source}: {message}")


class JointCountError(RobotDescriptionError):
    """A robot does not have exactly twelve actuated leg joints.

    Attributes:
        count: Number of leg joints found.
    """

    def __init__(self, source: object, count: int, detail: str = "") -> None:
        self.count = count
        message = f"a biped needs exactly 12 actuated leg joints, found {count}"
        super().__init__(source, message + (f" ({detail})" if detail else ""))


class FrameNotFoundError(RobotDescriptionError):
    """A frame or joint named in a robot description is not in its model.

    Attributes:
        frame: The missing frame or joint name.
    """

    def __init__(self, source: object, frame: str, kind: str = "frame") -> None:
        self.frame = frame
        super().__init__(source, f"{kind} {frame!r} is not in the URDF model")


class PlanningError(ZmpqError):
    """A walk planner found no trajectory (its solver failed or was infeasible)."""
