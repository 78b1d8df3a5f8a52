"""The registry that gives each kind of part (a hub class, a latch class) its Exudyn behaviour."""
from __future__ import annotations

from ..case import ParameterError


class Kinds(dict):
    """Part class -> its behaviour record; ``of(part)`` looks one up, naming the part and where to
    register one when it has none."""

    def __init__(self, part: str, module: str):
        super().__init__()
        self.part, self.module = part, module

    def register(self, cls: type, kind) -> None:
        """Give part class ``cls`` its Exudyn behaviour ``kind``."""
        self[cls] = kind

    def of(self, part):
        """The behaviour of ``part`` (ParameterError for a class with none)."""
        try:
            return self[type(part)]
        except KeyError:
            raise ParameterError(f"the Exudyn model has no behaviour for {self.part} {part!r}: register one with "
                                 f"{self.module}.register") from None
