"""shoal_client: a Python client of shoal's HTTP API (docs/api.md, docs/python.md).

    import shoal_client
    client = shoal_client.Client("http://127.0.0.1:8080")
    client.start()
    client.wait(status="finished", timeout=600)
    h = client.history(series=["formation_error"])   # numpy: h["formation_error"][sample, follower, xyz..]

    result = shoal_client.run("missions/paper.json", t_end=100)   # a private server
"""

from .client import Client
from .errors import *  # noqa: F401,F403  (the typed errors, one per refusal kind)
from .errors import ShoalError
from .events import Event
from .private import RunResult, Server, run

__all__ = ["Client", "Event", "RunResult", "Server", "ShoalError", "run"]
__version__ = "1.0.0"
