"""A live server of the browser app on 127.0.0.1 (uvicorn in a thread) for the web tests."""

import socket
import threading
import time

import pytest


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="session")
def live_server(tmp_path_factory):
    """Base URL of the app served by uvicorn on a free port of 127.0.0.1."""
    import uvicorn

    from jointride.web.api import create_app

    temp_root = tmp_path_factory.mktemp("uploads")
    app = create_app(temp_root=str(temp_root))
    config = uvicorn.Config(app, host="127.0.0.1", port=free_port(), log_level="warning",
                            lifespan="off", ws="none")
    server = uvicorn.Server(config)
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 30.0  # startup is well under a second; 30 s under load
    while not server.started:
        if time.monotonic() > deadline or not thread.is_alive():
            raise RuntimeError("the test server did not start")
        time.sleep(0.05)
    yield f"http://127.0.0.1:{config.port}", temp_root
    server.should_exit = True
    thread.join(timeout=10)


@pytest.fixture(scope="session")
def doubled_example():
    """The example ERD file with every elevation doubled, in exact decimal text
    (2 x -2.668 = -5.336): another profile of the same layout, IRI twice the example's."""
    from decimal import Decimal
    from importlib.resources import files

    data = (files("jointride") / "data" / "example_jcp.erd").read_bytes()
    head, body = data.decode().split("END\n", 1)
    rows = [" ".join(str(2 * Decimal(v)) for v in line.split()) for line in body.splitlines()]
    return (head + "END\n" + "\n".join(rows) + "\n").encode()
