"""Guards of the server that need no web framework: the request-rate cap (a token bucket
per client address) and the check of the ``Host`` and ``Origin`` headers against DNS
rebinding (see docs/serve.md)."""

from __future__ import annotations

import ipaddress
import re
import socket
import threading
import time
from collections.abc import Callable
from urllib.parse import urlsplit


class RateLimiter:
    """Allow ``burst`` requests at once and ``rate_per_s`` sustained, per client.

    Parameters
    ----------
    rate_per_s : float
        Tokens added per second (sustained requests per second), > 0.
    burst : int
        Bucket size (requests allowed back to back), >= 1.
    clock : callable, optional
        Returns the time in seconds (``time.monotonic`` by default; tests pass their own).
    max_clients : int
        Buckets kept; the oldest are forgotten beyond this.
    """

    def __init__(self, rate_per_s: float, burst: int, *,
                 clock: Callable[[], float] = time.monotonic, max_clients: int = 1024) -> None:
        if not rate_per_s > 0.0 or burst < 1:
            raise ValueError("rate_per_s must be > 0 and burst >= 1")
        self.rate_per_s = float(rate_per_s)
        self.burst = int(burst)
        self._clock = clock
        self._max_clients = max_clients
        self._buckets: dict[str, tuple[float, float]] = {}
        self._lock = threading.Lock()

    def allow(self, client: str) -> bool:
        """Take one token for ``client``; False if its bucket is empty."""
        now = self._clock()
        with self._lock:
            tokens, last = self._buckets.pop(client, (float(self.burst), now))
            tokens = min(float(self.burst), tokens + (now - last) * self.rate_per_s)
            allowed = tokens >= 1.0
            if allowed:
                tokens -= 1.0
            self._buckets[client] = (tokens, now)
            while len(self._buckets) > self._max_clients:
                self._buckets.pop(next(iter(self._buckets)))
            return allowed


_IPV4_FORM = re.compile(r"^[0-9A-Fa-fXx.]+$")
"""Characters of an IPv4 address in any form the C library reads (``127.1``, ``0x7f.1``):
``socket.inet_aton`` alone would also accept text after a space."""
_HOST_HEADER = re.compile(r"^(?:\[(?P<v6>[0-9A-Fa-f:.]+)\]|(?P<name>[^\[\]:@/\s]+))"
                          r"(?::(?P<port>[0-9]{1,5}))?$")
_WILDCARDS = ("0.0.0.0", "::")


def canonical_host(name: str) -> str:
    """``name`` in one spelling per host: lower case, without IPv6 brackets or a trailing dot,
    an IPv4 address as four decimal numbers (``127.1`` -> ``127.0.0.1``), an IPv6 address
    compressed.

    Examples
    --------
    >>> canonical_host("127.1"), canonical_host("[::0:1]"), canonical_host("LocalHost.")
    ('127.0.0.1', '::1', 'localhost')
    """
    text = name.strip()
    if text.startswith("[") and text.endswith("]"):
        text = text[1:-1]
    text = text.lower().removesuffix(".")
    if _IPV4_FORM.match(text):
        try:
            return socket.inet_ntoa(socket.inet_aton(text))
        except OSError:
            return text
    if ":" in text:
        try:
            return ipaddress.IPv6Address(text).compressed
        except ValueError:
            return text
    return text


def is_loopback_host(name: str) -> bool:
    """True if ``name`` always means this machine: ``localhost``, an address of
    127.0.0.0/8 in any spelling (``127.0.0.1``, ``127.1``), ``::1`` (with or without
    brackets) or ``::ffff:127.x.y.z``.

    Examples
    --------
    >>> [is_loopback_host(h) for h in ("localhost", "127.1", "[::1]", "10.0.0.1", "evil.example")]
    [True, True, True, False, False]
    """
    host = canonical_host(name)
    if host == "localhost":
        return True
    try:
        address = ipaddress.ip_address(host)
    except ValueError:
        return False
    if isinstance(address, ipaddress.IPv6Address) and address.ipv4_mapped is not None:
        address = address.ipv4_mapped
    return address.is_loopback


def _is_ip(host: str) -> bool:
    try:
        ipaddress.ip_address(host)
    except ValueError:
        return False
    return True


class HostCheck:
    """Which ``Host`` and ``Origin`` headers the server answers (the DNS-rebinding guard).

    A page of another site can make the browser send requests to this server under the
    other site's name (DNS rebinding: the name is made to resolve to 127.0.0.1); the browser
    then lets that page read the answers. Such a request carries the other name in its
    ``Host`` header, and a request a page of another site sends carries that site in its
    ``Origin`` header: both are refused.

    Parameters
    ----------
    configured_host : str
        The address the server listens on (``--host``); it is accepted beside the loopback
        names. For a wildcard address (``0.0.0.0``, ``::``) any IP address is accepted as
        well: a request naming an address cannot come from a rebound name.
    """

    def __init__(self, configured_host: str) -> None:
        self.given = configured_host
        self.configured = canonical_host(configured_host)
        self.any_address = self.configured in _WILDCARDS

    def allowed(self, host: str) -> bool:
        """True if the host name or address ``host`` (no port) is one this server answers."""
        name = canonical_host(host)
        return (is_loopback_host(name) or name == self.configured
                or (self.any_address and _is_ip(name)))

    def host_problem(self, header: str | None) -> str | None:
        """Why the ``Host`` header ``header`` is refused, or None if it is accepted."""
        if not header:
            return "the request has no Host header"
        match = _HOST_HEADER.match(header)
        if match is None or not self.allowed(match.group("v6") or match.group("name")):
            return (f"the Host header {_shown(header)} is not this server's address "
                    f"(accepted: localhost, 127.x.x.x, [::1] or --host {self.given})")
        return None

    def origin_problem(self, header: str | None, port: int) -> str | None:
        """Why the ``Origin`` header ``header`` of a state-changing request to a server on
        ``port`` is refused, or None if it is accepted (a request without one is)."""
        if header is None:
            return None
        try:
            parts = urlsplit(header)
            origin_port = parts.port
        except ValueError:
            parts, origin_port = None, None
        ok = (parts is not None and parts.scheme in ("http", "https")
              and parts.hostname is not None and self.allowed(parts.hostname)
              and not (parts.username or parts.password or parts.path.strip("/")
                       or parts.query or parts.fragment)
              and (origin_port or (443 if parts.scheme == "https" else 80)) == port)
        if not ok:
            return (f"the Origin header {_shown(header)} is not this page "
                    f"(http://HOST:{port} with HOST localhost, 127.x.x.x, [::1] or "
                    f"--host {self.given})")
        return None


def _shown(header: str) -> str:
    """A header as quoted in a refusal: repr, at most 80 characters of it."""
    return repr(header[:80] + ("..." if len(header) > 80 else ""))


__all__ = ["HostCheck", "RateLimiter", "canonical_host", "is_loopback_host"]
