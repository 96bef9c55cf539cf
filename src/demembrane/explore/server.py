"""Serving the explorer: a Panel server in this process, on 127.0.0.1 by default.

`serve` checks the address before anything starts (a non-loopback host needs
``allow_remote`` and is warned about), warms the compiled kernels so the first change on
the page is as fast as the others, and serves one `Page` per browser session; the page's
background jobs are stopped when its session ends and when the server stops.
"""

from __future__ import annotations

import ipaddress
import signal
import socket
import sys

from ..errors import InputError

LOOPBACK = "127.0.0.1"


def is_loopback(host: str) -> bool:
    """Whether `host` names only this machine (127.0.0.0/8, ::1 or "localhost")."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def check_address(host: str, port: int, allow_remote: bool) -> None:
    """Refuse a port out of range, or a non-loopback `host` without `allow_remote`."""
    if not 0 <= port <= 65535:
        raise InputError(f"--port must be in 0…65535, got {port}")
    if ":" in host:  # Bokeh's origin check reads host:port and cannot take an IPv6 address
        raise InputError(f"--host {host}: IPv6 addresses are not supported; use 127.0.0.1")
    if not is_loopback(host) and not allow_remote:
        raise InputError(
            f"--host {host} would serve the explorer beyond this machine; it binds only to "
            f"{LOOPBACK} unless --allow-remote is also given"
        )


def free_port(host: str = LOOPBACK) -> int:
    """A port that is free on `host` now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind((host, 0))
        return s.getsockname()[1]


def warm_up(spec: str):
    """The snapshot of the case as loaded (every new page starts from it), taken once;
    the fork server of the pages' workers starts now too (`explore.solver`)."""
    from .controls import Explorer
    from .snapshot import take
    from .solver import FastSolver

    FastSolver(lambda *_: None).close()  # starts the fork server, which warms itself
    return take(Explorer.from_case(spec))


def serve(
    spec: str,
    port: int,
    host: str = LOOPBACK,
    show: bool = True,
    allow_remote: bool = False,
    announce=print,
) -> None:
    """Serve the explorer of case `spec` until interrupted; `announce` gets the line
    that says where (the tests wait for it)."""
    check_address(host, port, allow_remote)
    from .controls import Explorer

    name = Explorer.from_case(spec).name  # a bad case is refused before anything starts
    initial = warm_up(spec)
    import panel as pn

    from .layout import app, close_pages

    port = free_port(host) if port == 0 else port
    origins = [f"{host}:{port}"] + ([f"localhost:{port}"] if is_loopback(host) else [])
    url = f"http://{host}:{port}/"
    try:
        server = pn.serve(
            {"/": lambda: app(spec, initial)},
            port=port,
            address=host,
            show=False,
            start=False,
            websocket_origin=origins,
            title=f"demembrane explore: {name}",
            num_procs=1,
            check_unused_sessions=2000,
            unused_session_lifetime=5000,
        )
    except OSError as exc:
        raise InputError(f"--port {port}: cannot listen on {host} ({exc.strerror})") from None
    announce(f"demembrane explore: serving {name} at {url} (Ctrl-C to stop)")
    sys.stdout.flush()
    if show:
        import webbrowser

        webbrowser.open(url)
    loop = server.io_loop
    signal.signal(signal.SIGTERM, lambda *_: loop.add_callback_from_signal(loop.stop))
    try:
        loop.start()
    except KeyboardInterrupt:
        pass
    finally:  # every page's worker and background jobs go with the server
        close_pages()
        server.stop()
