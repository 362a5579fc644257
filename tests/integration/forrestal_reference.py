"""tests/benchmark/forrestal.py (the DESIGN §8.1 band, checked against DESIGN by
verification.forrestal_band) for the integration tests."""
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "benchmark"))
from forrestal import band, readings  # noqa: E402,F401
