"""``avglove serve``: the interactive glove designer in the browser."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..errors import AvgloveError
from ._common import Command, integer
from ._options import add_hand_option, add_report_options

__all__ = ["COMMAND", "make_server"]

THREADS = 8
"""Worker threads of the server: at most this many requests are handled at once."""
CHANNEL_TIMEOUT_S = 30
"""An idle or half-sent connection is closed after this many seconds."""
SERVER_BODY_LIMIT = 1024 * 1024
"""The server refuses a body larger than this from its ``Content-Length``, before reading it (a plain 413);
a smaller one over the app's cap (16 KiB) gets the app's JSON 413 without the app reading it."""
CONNECTION_LIMIT = 1000
"""Connections held open at once: far more than idle or slow clients can tie up before the timeout."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--host",
        default="127.0.0.1",
        help="address to bind; one that is not loopback needs --allow-remote (default: 127.0.0.1, loopback only)",
    )
    parser.add_argument(
        "--allow-remote",
        action="store_true",
        help="allow a --host other machines can reach: the API has no authentication, so anyone who can "
        "reach the port can use it (default: off)",
    )
    parser.add_argument(
        "--port", type=integer(1, 65535), default=8765, help="port, 1 to 65535 (default: 8765)"
    )
    parser.add_argument(
        "--data",
        default=".",
        metavar="DIR",
        help="folder of finished optimize runs shown by the page (default: .)",
    )
    parser.add_argument(
        "--allow-host",
        dest="allow_hosts",
        action="append",
        default=[],
        metavar="NAME",
        help="a further host name browsers may use in the Host header, beside the bound host, "
        "localhost, 127.0.0.1 and [::1]; repeatable (default: none)",
    )
    parser.add_argument(
        "--threads",
        type=integer(1, 64),
        default=THREADS,
        help=f"worker threads: requests handled at once, 1 to 64 (default: {THREADS})",
    )
    parser.add_argument(
        "--channel-timeout",
        dest="channel_timeout",
        type=integer(1, 3600),
        default=CHANNEL_TIMEOUT_S,
        help=f"seconds after which an idle or half-sent connection is closed (default: {CHANNEL_TIMEOUT_S})",
    )
    add_hand_option(parser, settable=False)
    add_report_options(
        parser,
        json_help='when the server stops (Ctrl-C), print {"url": ..., "stopped": true} on stdout (default: off)',
        quiet_help="no line on stderr saying where the designer is served (the warning of a --host other machines "
        "can reach stays)",
    )


def _bound_socket(host: str, port: int) -> Any:
    """A listening socket on ``host:port``; every failure is a one-line error and closes the socket."""
    import socket

    try:
        family, kind, proto, _, address = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)[0]
    except (OSError, UnicodeError, ValueError) as error:
        reason = getattr(error, "strerror", None) or " ".join(str(error).split())
        raise AvgloveError(f"--host {host!r} is not allowed: it does not resolve ({reason})") from None
    sock = socket.socket(family, kind, proto)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind(address)
        sock.listen(64)
    except OSError as error:
        sock.close()
        raise AvgloveError(
            f"--port {port} on --host {host}: cannot serve there: {error.strerror or error}"
        ) from None
    return sock


def make_server(args: argparse.Namespace) -> Any:
    """Bind a waitress server (nothing is served yet): a busy port or a bad host is a one-line error here.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed ``avglove serve`` options (``data``, ``host``, ``port``, ``allow_hosts``, ``threads``,
        ``channel_timeout``, ``allow_remote``, optionally ``hand``).

    Returns
    -------
    waitress.server.BaseWSGIServer
        The bound server; ``run()`` serves, ``close()`` releases the port.

    Examples
    --------
    >>> import argparse
    >>> args = argparse.Namespace(host="127.0.0.1", port=0, data=".", allow_hosts=[], threads=2,
    ...                           channel_timeout=30, allow_remote=False)
    >>> server = make_server(args)
    >>> int(server.effective_port) > 0
    True
    >>> server.close()
    """
    from waitress.server import create_server

    from ..serve.app import create_app

    if not args.host or "\0" in args.host or args.host != args.host.strip():
        raise AvgloveError(f"--host {args.host!r} is not allowed: an address such as 127.0.0.1")
    if not _loopback(args.host) and not getattr(args, "allow_remote", False):
        raise AvgloveError(
            f"--host {args.host} is not allowed without --allow-remote: it is reachable from other machines "
            "and the API has no authentication"
        )
    for name in args.allow_hosts:
        if not name or any(c in name for c in " /\\\0@"):
            raise AvgloveError(
                f"--allow-host {name!r} is not allowed: a host name such as designer.lab.example"
            )
    from ..core.hands import get_hand

    hand = get_hand(getattr(args, "hand", "thesis"))
    app = create_app(args.data, host=args.host, allow_hosts=tuple(args.allow_hosts), hand=hand)
    sock = _bound_socket(args.host, args.port)
    try:
        server = create_server(
            app,
            sockets=[sock],
            threads=args.threads,
            channel_timeout=args.channel_timeout,
            connection_limit=CONNECTION_LIMIT,
            backlog=1024,
            max_request_body_size=SERVER_BODY_LIMIT,
            cleanup_interval=min(30, args.channel_timeout),
            ident="avglove",
        )
    except BaseException:
        sock.close()
        raise
    server.channel_class = _json_error_channel()
    return server


def _json_error_channel() -> type:
    """waitress's connection class with its own error replies (400, 413, 431, 501) as the app's: JSON, one
    line, with the security headers (waitress answers these before the app sees the request)."""
    import json

    from waitress.channel import HTTPChannel
    from waitress.task import ErrorTask

    from ..serve.app import SECURITY_HEADERS

    class JsonErrorTask(ErrorTask):
        def execute(self) -> None:
            error = self.request.error
            message = " ".join(f"{error.reason}: {error.body}".split())[:500]
            body = json.dumps({"error": message}).encode("utf-8")
            self.status = f"{error.code} {error.reason}"
            self.response_headers.extend(
                [
                    ("Content-Type", "application/json"),
                    ("Cache-Control", "no-store"),
                    *SECURITY_HEADERS.items(),
                ]
            )
            self.set_close_on_finish()
            self.content_length = len(body)
            self.write(body)

    return type("JsonErrorChannel", (HTTPChannel,), {"error_task_class": JsonErrorTask})


def _loopback(host: str) -> bool:
    """Whether ``host`` is a loopback address or ``localhost`` (reachable from this machine only)."""
    import ipaddress

    if host.lower() == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    server = make_server(args)
    host = f"[{args.host.strip('[]')}]" if ":" in args.host else args.host
    url = f"http://{host}:{server.effective_port}/"
    if not _loopback(args.host):
        print(
            f"avglove serve: warning: {url} is reachable from other machines and the API has no authentication",
            file=sys.stderr,
            flush=True,
        )
    try:  # from the line that says it serves, Ctrl-C is how it stops
        if not args.quiet:
            print(f"avglove designer on {url} (Ctrl-C to stop)", file=sys.stderr, flush=True)
        server.run()
    except KeyboardInterrupt:
        pass
    finally:
        server.close()
    return {"url": url, "stopped": True}, ""


COMMAND = Command(
    "serve",
    "the interactive glove designer in the browser",
    "Serve the glove designer page and its JSON API (loopback only unless --host says otherwise).",
    add_arguments,
    run,
    ends_on_ctrl_c=True,
)
"""The ``avglove serve`` command: its options and what it runs."""
