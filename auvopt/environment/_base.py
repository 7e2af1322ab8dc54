"""Content-keyed immutable base class of every environment object.

The objects key a cache of built NLPs and are pickled to worker processes, so equality
and hashing use :attr:`Keyed.key` (class name, parameters, SHA-1 of array bytes), and
pickling rebuilds the object from its constructor arguments (re-validated, with fresh
CasADi interpolants).
"""

from __future__ import annotations

import dataclasses
from abc import ABC, abstractmethod
from typing import Any

from auvopt.errors import InvalidInput

__all__ = ["Keyed", "check_symbol"]


class Keyed(ABC):
    """Base of frozen dataclasses compared, hashed and pickled by content."""

    @property
    @abstractmethod
    def key(self) -> tuple[Any, ...]:
        """Hashable content key: class name, parameters, SHA-1 digests of arrays."""

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Keyed):
            return NotImplemented
        return type(self) is type(other) and self.key == other.key

    def __hash__(self) -> int:
        return hash(self.key)

    def __reduce__(self) -> tuple[Any, ...]:
        args = tuple(getattr(self, f.name) for f in dataclasses.fields(self)  # type: ignore[arg-type]
                     if f.init)
        return (type(self), args)


def check_symbol(name: str, p: Any, rows: int) -> None:
    """InvalidInput unless the CasADi expression ``p`` is a ``(rows, 1)`` column."""
    shape = getattr(p, "shape", None)
    if shape != (rows, 1):
        raise InvalidInput(f"{name} must be a CasADi column of shape ({rows}, 1), got {shape}")
