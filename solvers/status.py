"""Status enumerations with a message per member, for the solvers' results.

A result's ``status`` is a member of an :class:`enum.IntEnum`: it compares,
hashes, formats and serialises (JSON, CSV) as the integer it stands for, so
that ``int(status)`` and every printed output stay those integers, and it
carries ``message``, the sentence that explains it.
"""
from __future__ import annotations

import enum


class MessageStatus(enum.IntEnum):
    """An IntEnum whose members are declared as ``NAME = value, "message"``.

    Example::

        class Status(MessageStatus):
            CONVERGED = 0, "converged"

        Status.CONVERGED == 0, Status(0).message == "converged"
    """

    message: str

    def __new__(cls, value: int, message: str):
        member = int.__new__(cls, value)
        member._value_ = value
        member.message = message
        return member
