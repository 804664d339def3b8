"""A TCP server for device emulators: one client at a time, served on a background thread.

Devices such as the Inspire hand talk to one client at a time; here a second client's connection waits in
the listen backlog until the first one leaves. Subclasses implement :meth:`serve_client`.
"""

import logging
import socket
import threading

log = logging.getLogger(__name__)


class SingleClientServer:
    name = "emulator"

    def __init__(self, host: str = "127.0.0.1", port: int = 0):
        self.host, self.port = host, port
        self._listener: socket.socket | None = None
        self._client: socket.socket | None = None
        self._thread: threading.Thread | None = None
        self._running = threading.Event()
        self._client_lock = threading.Lock()

    @property
    def address(self) -> tuple[str, int]:
        """(host, port) it listens on; the port is the real one when constructed with port 0."""
        return self.host, self.port

    def start(self):
        listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        listener.bind((self.host, self.port))
        listener.listen(4)
        self.port = listener.getsockname()[1]
        self._listener = listener
        self._running.set()
        self._thread = threading.Thread(target=self._accept_loop, name=f"{self.name}-{self.port}", daemon=True)
        self._thread.start()
        log.info("%s listening on %s:%d", self.name, self.host, self.port)
        return self

    def stop(self) -> None:
        """Close the listener and the client (like pulling the device's cable) and wait for the thread."""
        self._running.clear()
        if self._listener is not None:
            _shutdown(self._listener)
            self._listener.close()
        self.drop_client()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
        self._listener = self._thread = None

    def drop_client(self) -> None:
        """Close the current client's connection (fault injection; also used by :meth:`stop`)."""
        with self._client_lock:
            if self._client is not None:
                _shutdown(self._client)

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()

    def serve_client(self, conn: socket.socket) -> None:
        """Talk to one client until it leaves (``recv`` returns b"") or the connection breaks."""
        raise NotImplementedError

    def _accept_loop(self) -> None:
        while self._running.is_set():
            try:
                conn, peer = self._listener.accept()
            except OSError:
                return  # listener closed by stop()
            conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            with self._client_lock:
                self._client = conn
            log.info("%s: client %s:%d connected", self.name, *peer)
            try:
                self.serve_client(conn)
            except OSError as err:
                log.info("%s: client %s:%d: %s", self.name, *peer, err)
            finally:
                with self._client_lock:
                    self._client = None
                conn.close()
                log.info("%s: client %s:%d left", self.name, *peer)


def _shutdown(sock: socket.socket) -> None:
    try:
        sock.shutdown(socket.SHUT_RDWR)
    except OSError:
        pass  # not connected any more


def recv_exact(conn: socket.socket, n: int) -> bytes | None:
    """Exactly ``n`` bytes, or None when the peer closed the connection first."""
    buf = bytearray()
    while len(buf) < n:
        chunk = conn.recv(n - len(buf))
        if not chunk:
            return None
        buf += chunk
    return bytes(buf)
