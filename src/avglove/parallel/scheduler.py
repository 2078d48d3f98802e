"""A client of a running Dask scheduler: its address checked, the connection given up on at a deadline."""

from __future__ import annotations

import queue
import re
import threading
from typing import Any

from ..errors import AvgloveError

__all__ = ["CONNECT_TIMEOUT_S", "check_scheduler", "connect_scheduler"]


CONNECT_TIMEOUT_S = 10.0
"""How long a connection to ``--scheduler`` may take, handshake included (s)."""


def check_scheduler(address: str, option: str = "--scheduler") -> str:
    """``address`` as ``tcp://HOST:PORT``, or a one-line error saying what is allowed.

    Parameters
    ----------
    address : str
        ``HOST:PORT`` or ``tcp://HOST:PORT``.
    option : str, default "--scheduler"
        The option that gave it, as the message names it.

    Returns
    -------
    str
        The address with its scheme.

    Raises
    ------
    AvgloveError
        Naming the option, the value and what is allowed.

    Examples
    --------
    >>> check_scheduler("127.0.0.1:8786")
    'tcp://127.0.0.1:8786'
    >>> check_scheduler("127.0.0.1:0")
    Traceback (most recent call last):
    ...
    avglove.errors.AvgloveError: --scheduler '127.0.0.1:0' is not allowed: a Dask scheduler address tcp://HOST:PORT (port 1 to 65535)
    """
    text = address.strip()
    if "://" not in text:
        text = "tcp://" + text
    match = re.fullmatch(r"tcp://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9.-]+):([0-9]{1,5})", text)
    if match is None or not 0 < int(match.group(2)) < 65536:
        raise AvgloveError(
            f"{option} {address!r} is not allowed: a Dask scheduler address tcp://HOST:PORT (port 1 to 65535)"
        )
    return text


def connect_scheduler(option_value: str, option: str = "--scheduler") -> Any:
    """A client of the scheduler at ``option_value``, or a one-line error within :data:`CONNECT_TIMEOUT_S`.

    The connection is made in a helper thread that is given up on at the deadline: a peer that accepts
    and then says nothing (or garbage) would otherwise hold the handshake for minutes.

    Parameters
    ----------
    option_value : str
        The scheduler's address as the user gave it (see :func:`check_scheduler`).
    option : str, default "--scheduler"
        The option that gave it, as messages name it.

    Returns
    -------
    distributed.Client
        Connected, not set as Dask's default client.

    Raises
    ------
    AvgloveError
        The address is malformed, the connection failed, or nothing answered in time.
    """
    import dask
    from dask.distributed import Client

    address = check_scheduler(option_value, option)
    timeout = f"{CONNECT_TIMEOUT_S:g}s"
    answer: queue.Queue = queue.Queue()

    def connect() -> None:
        try:
            with dask.config.set({"distributed.comm.timeouts.connect": timeout}):
                answer.put(Client(address, timeout=timeout, set_as_default=False))
        except BaseException as error:  # noqa: BLE001 - handed to the caller, who reports it
            answer.put(error)

    threading.Thread(target=connect, name="avglove-scheduler-connect", daemon=True).start()
    try:
        result = answer.get(timeout=CONNECT_TIMEOUT_S + 5)
    except queue.Empty:
        raise AvgloveError(
            f"{option} {option_value!r} cannot be used: no Dask scheduler answered within "
            f"{CONNECT_TIMEOUT_S + 5:g} s"
        ) from None
    if isinstance(result, BaseException):
        reason = " ".join(str(result).split()) or type(result).__name__
        raise AvgloveError(f"{option} {option_value!r} cannot be used: {reason[:200]}") from None
    return result
