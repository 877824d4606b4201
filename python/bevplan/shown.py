"""How a value a caller gave appears in an error message."""

from __future__ import annotations


def shown(value: object, limit: int = 60) -> str:
    """``repr(value)``, never longer than ``limit`` characters (a 400-digit integer, a list)."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."
