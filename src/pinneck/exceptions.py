"""Exceptions raised by pinneck.

Every error a user can cause derives from :class:`PinneckError`. Subclasses carry the data
needed to fix the input (the file, the key, the value found, what is allowed), so that a
message never has to be parsed.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path


class PinneckError(Exception):
    """Base class of every error raised by pinneck on bad input or failed runs."""


class InputError(PinneckError, ValueError):
    """A value in a file or an argument is not allowed: the one error type of bad input.

    Every check of an input (files, Python arguments, command-line options) raises this class
    or a subclass (:class:`ModelError`, :class:`NotFoundError`), so ``except InputError``
    catches every bad input and its attributes say where the value was.

    Attributes:
        source: File path or argument name the value came from.
        key: Dotted key (``tissue.c1_head.ry.k0``) or field name, or ``None``.
        value: The value that was found.
        allowed: Human-readable description of what is allowed.
        line: 1-based line of the file the value is on, or ``None``.
    """

    def __init__(
        self, source: str | Path, key: str | None, value: object, allowed: str, *,
        line: int | None = None, detail: str | None = None,
    ) -> None:
        self.source = str(source)
        self.key = key
        self.value = value
        self.allowed = allowed
        self.line = line
        self.detail = detail
        where = self.source if line is None else f"{self.source}: line {line}"
        where = f"{where}: {key}" if key else where
        text = detail if detail is not None else f"found {value!r}; allowed: {allowed}"
        super().__init__(f"{where}: {text}")

    def anchored(self, source: str | Path, key: str | None) -> InputError:
        """The same error re-anchored on ``source`` (a scenario file) and ``key``.

        Used where a value read from one file is checked by code that only knows a short
        name (``"helmet"``, ``"integration"``): the copy names the file and the full key.
        """
        return InputError(source, key, self.value, self.allowed, line=self.line,
                          detail=self.detail)


class ModelError(InputError):
    """The URDF model is malformed or physically impossible.

    Attributes:
        source: URDF file path.
        link: Offending link or joint name, if any (also ``key``).
    """

    def __init__(self, source: str | Path, link: str | None, message: str, *,
                 line: int | None = None) -> None:
        self.link = link
        super().__init__(source, f"link '{link}'" if link else None, None, message, line=line,
                         detail=message)
        self.key = link


class ImpossibleInertiaError(ModelError):
    """A link's inertia cannot belong to a rigid body.

    Attributes:
        principal_moments: Principal moments of inertia found [kg·m²].
    """

    def __init__(
        self, source: str | Path, link: str, message: str, principal_moments: Iterable[float]
    ) -> None:
        self.principal_moments = tuple(float(x) for x in principal_moments)
        super().__init__(source, link, message)


class NotFoundError(InputError, KeyError):
    """A named item (joint, body, channel, bundled file) does not exist.

    Attributes:
        kind: What was looked for (``"joint"``, ``"body"``, ``"channel"``...).
        name: The name asked for.
        available: The names that do exist.
    """

    def __init__(self, kind: str, name: str, available: Iterable[str], *,
                 source: str | Path | None = None, key: str | None = None) -> None:
        self.kind = kind
        self.name = name
        self.available = sorted(available)
        allowed = ", ".join(self.available) or "(none)"
        text = f"no {kind} named {name!r}; available: {allowed}"
        super().__init__(kind if source is None else source, key, name, allowed, detail=text)
        where = "" if source is None else f"{source}: {key}: " if key else f"{source}: "
        self.args = (where + text,)

    def __str__(self) -> str:  # KeyError would otherwise quote the message
        return str(self.args[0])


class IntegrationError(PinneckError, RuntimeError):
    """The time integration failed or diverged.

    Attributes:
        time: Simulated time at which it stopped [s].
        joint: Joint whose coordinates were worst at that time, if known.
    """

    def __init__(self, message: str, time: float, joint: str | None = None) -> None:
        self.time = float(time)
        self.joint = joint
        super().__init__(message)


class BudgetError(IntegrationError):
    """A run would exceed, or exceeded, one of its budgets (steps, wall-clock time, samples).

    Attributes:
        limit: Name of the limit (``max_steps``, ``time_budget_s``...), an
            :class:`~pinneck.physics.simulate.IntegrationOptions` field.
        value: The limit's value.
    """

    def __init__(self, message: str, time: float, limit: str, value: float) -> None:
        self.limit = limit
        self.value = value
        super().__init__(message, time)
