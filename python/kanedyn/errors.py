"""The exceptions kanedyn raises (the C++ kanedyn::Error, translated)."""

from __future__ import annotations

from typing import Optional


class KanedynError(Exception):
    """Base of kanedyn's errors: ``message`` and, when known, ``file``, ``line`` and ``column``."""

    def __init__(self, message: str, file: Optional[str] = None, line: Optional[int] = None,
                 column: Optional[int] = None):
        self.message = message
        self.file = file
        self.line = line
        self.column = column
        super().__init__(self.__str__())

    def __str__(self) -> str:
        where = ""
        if self.file:
            where = self.file
            if self.line:
                where += f":{self.line}"
                if self.column:
                    where += f":{self.column}"
            where += ": "
        return where + self.message


class KanedynWarning(UserWarning):
    """A result kanedyn doubts (the command line's "kanedyn: warning: ..."): an impact impulse that
    pulls, an impact that gains kinetic energy. The result is returned; the warning says why to
    look at it."""


class ModelError(KanedynError):
    """A model that cannot be read or compiled, located in its file (file:line:column)."""


class SolveError(KanedynError):
    """A numeric call that failed: a singular matrix, Newton not converging, a bad state."""
