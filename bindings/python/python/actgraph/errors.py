"""The exceptions of actgraph.

``SceneError`` is bad input, as the command line's exit code 2: it names
the file and the field. ``NoPlanError`` is valid input with no strategy that
reaches the goal, as exit code 3.
"""

from __future__ import annotations

from typing import Any, Optional

__all__ = ["ActgraphError", "SceneError", "NoPlanError"]


class ActgraphError(Exception):
    """The base of actgraph's own exceptions."""


class SceneError(ActgraphError, ValueError):
    """A scene, its knowledge, a map or a setting is wrong.

    Attributes:
        file: the file that is wrong (the scene, a map, a knowledge file).
        field: the field path (``objects[2].shape``) or ``line L column C``; may be empty.
        message: what is wrong.
    """

    def __init__(self, file: str, field: str, message: str) -> None:
        self.file = file
        self.field = field
        self.message = message
        super().__init__(str(self))

    def __str__(self) -> str:
        where = f"{self.field}: " if self.field else ""
        return f"{self.file}: {where}{self.message}"

    def __reduce__(self) -> Any:
        return (type(self), (self.file, self.field, self.message))


class NoPlanError(ActgraphError):
    """The scene is valid, but no strategy reaches the goal.

    Attributes:
        message: the command line's message (file and reason).
        plan: the ``Plan`` (every strategy infeasible, ``best`` is None).
        reason: why there is no plan, the same text as the command line's
            and the JSON report's ``reason`` (the goal part that cannot be
            reached and why, or the budget that stopped the search).
    """

    def __init__(self, message: str, plan: Optional[Any] = None) -> None:
        self.message = message
        self.plan = plan
        self.reason: str = (getattr(plan, "reason", None) if plan is not None else None) or message
        super().__init__(message)

    def __reduce__(self) -> Any:
        return (type(self), (self.message, self.plan))
