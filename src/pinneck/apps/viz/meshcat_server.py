"""The meshcat server of ``pinneck replay``, bound to one address (loopback by default).

meshcat's own server (``meshcat.servers.zmqserver``) binds its ZeroMQ socket to 127.0.0.1 but
its web server (tornado's ``app.listen(port)``) to every interface, 0.0.0.0 and [::], so any
machine on the network can open the viewer. This script runs the same bridge with the web
server bound to ``--host`` too. It serves meshcat's page with the replay page's controls that
``pinneck replay`` sends (the :data:`PAGE_COMMAND`: legend, control bar, load colours, neck),
sends a page that opens later its animation after its objects (so that tracks on meshes bind
to them), and ends when its parent process ends (so a ``pinneck replay`` killed by any signal
leaves no server behind) or on SIGTERM, SIGHUP or SIGINT.

Run as a file (``python meshcat_server.py --host 127.0.0.1 --parent PID``), not as a module of
the package, so that starting it does not import pinneck. It prints ``zmq_url=...`` and
``web_url=...`` lines, as meshcat's server does. Only meshcat, tornado and pyzmq are used.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys

#: The ZeroMQ command (one frame of name, one of path, one of UTF-8 HTML) that sets the HTML the
#: viewer page gets before ``</body>``: the replay page's legend, control bar and script.
PAGE_COMMAND = "pinneck_page"


def main(argv: list[str] | None = None) -> None:
    """Start the bridge; serve until a signal or until the parent process is gone."""
    import tornado.ioloop
    import tornado.web
    from meshcat.servers.tree import walk
    from meshcat.servers.zmqserver import (
        VIEWER_HTML,
        VIEWER_ROOT,
        StaticFileHandlerNoCache,
        WebSocketHandler,
        ZMQWebSocketBridge,
    )

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--host", default="127.0.0.1",
                        help="address the web and ZeroMQ servers bind to (default 127.0.0.1)")
    parser.add_argument("--parent", type=int, default=None,
                        help="end when the process with this id is no longer the parent")
    args = parser.parse_args(argv)

    host = args.host

    class Bridge(ZMQWebSocketBridge):  # the web server bound to the same host as ZeroMQ
        page_extra = ""  # the replay page's controls, sent by pinneck replay (PAGE_COMMAND)

        def make_app(self):  # noqa: ANN202 - tornado's Application
            bridge = self

            class Page(tornado.web.RequestHandler):  # meshcat's page with pinneck's controls
                def get(self) -> None:
                    self.set_header("Cache-Control", "no-store, no-cache, must-revalidate")
                    self.write(bridge.page())

            class NoIcon(tornado.web.RequestHandler):  # browsers ask; a 404 is a console error
                def get(self) -> None:
                    self.set_status(204)

            app = tornado.web.Application([
                (r"/favicon\.ico", NoIcon),
                (r"/static/(?:index\.html)?", Page),
                (r"/static/(.*)", StaticFileHandlerNoCache,
                 {"path": VIEWER_ROOT, "default_filename": VIEWER_HTML}),
                (r"/", WebSocketHandler, {"bridge": self})])
            listen = app.listen
            app.listen = lambda port, **kw: listen(port, address=host, **kw)  # type: ignore
            return app

        def page(self) -> str:
            with open(os.path.join(VIEWER_ROOT, VIEWER_HTML), encoding="utf-8") as f:
                text = f.read()
            return text.replace("</body>", self.page_extra + "</body>", 1)

        def handle_zmq(self, frames):  # noqa: ANN001, ANN202 - meshcat's signature
            if frames[0].decode("utf-8") == PAGE_COMMAND:
                self.page_extra = frames[-1].decode("utf-8")
                self.zmq_socket.send(b"ok")
                return
            super().handle_zmq(frames)

        def send_scene(self, websocket):  # noqa: ANN001, ANN202 - the animations last
            animations = []
            for node in walk(self.tree):
                if node.object is not None:
                    websocket.write_message(node.object, binary=True)
                for p in node.properties:
                    websocket.write_message(p, binary=True)
                if node.transform is not None:
                    websocket.write_message(node.transform, binary=True)
                if node.animation is not None:
                    animations.append(node.animation)
            for a in animations:  # bound to the objects at their paths: after every object
                websocket.write_message(a, binary=True)

    bridge = Bridge(host=host)
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    loop = tornado.ioloop.IOLoop.current()

    def stop(*_: object) -> None:
        loop.add_callback_from_signal(loop.stop)

    for sig in (signal.SIGTERM, signal.SIGHUP, signal.SIGINT):
        signal.signal(sig, stop)
    if args.parent is not None:
        def watch() -> None:
            if os.getppid() != args.parent:  # the parent died: this server is an orphan
                loop.stop()
        tornado.ioloop.PeriodicCallback(watch, 500).start()
    loop.start()
    sys.exit(0)


if __name__ == "__main__":
    main()
