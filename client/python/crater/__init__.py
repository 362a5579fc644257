"""crater: Python client of the crater impact service (DESIGN §6).

    import crater
    client = crater.Client("127.0.0.1:50051")
    job = client.submit({"penetration": {"impactVelocity": 500}})
    for sample in client.watch(job):
        print(sample["time"], sample["penetration_depth"])
    client.fetch(job, "shot.h5")
    result = crater.results.load("shot.h5")

The gRPC part (Client) is imported on first use, so that `crater.results`
and `python3 -m crater plot` work where only h5py and matplotlib are.
"""
from . import results
from .campaign import Campaign

__all__ = [
    "Client",
    "CraterError",
    "SpecError",
    "NotFoundError",
    "QueueFullError",
    "AuthenticationError",
    "NotReadyError",
    "HISTORY_NAMES",
    "TERMINAL_STATES",
    "results",
    "Campaign",
]

_CLIENT_NAMES = set(__all__) - {"results", "Campaign"}


def __getattr__(name):
    if name in _CLIENT_NAMES:
        from . import client

        return getattr(client, name)
    raise AttributeError(f"module 'crater' has no attribute {name!r}")
