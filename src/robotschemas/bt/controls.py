"""Control libraries (placeholder)."""
from __future__ import annotations

from typing import Any

from .nodes import Control

__all__ = ["expand_control", "load_controls", "nav2_controls"]
def nav2_controls() -> dict[str, Control]:
    return {}
def load_controls(path: str, text: str) -> dict[str, Control]:
    return {}
def expand_control(mapper: Any, el: Any, sc: Any) -> str:
    raise NotImplementedError
