"""Reading a crater result file (DESIGN §5 is the layout).

    result = crater.results.load("shot.h5")
    result.history["penetration_depth"]   # numpy array, one value per sample
    result.summary["residual_velocity"]   # final values and run statistics
    result.spec["penetration"]            # the spec that ran, defaults filled in
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field

import numpy as np


def _plain(value):
    """An HDF5 attribute as a plain Python value."""
    if isinstance(value, bytes):
        return value.decode("utf-8", errors="replace")
    if isinstance(value, np.ndarray):
        if value.shape == () or value.size == 1:
            return _plain(value.reshape(-1)[0])
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value


@dataclass
class Result:
    path: str
    history: dict = field(default_factory=dict)   # name -> 1-D numpy array
    summary: dict = field(default_factory=dict)   # /summary attributes
    spec: dict = field(default_factory=dict)      # spec_json, parsed
    attrs: dict = field(default_factory=dict)     # every attribute of /

    @property
    def status(self) -> str:
        return self.attrs.get("status", "")

    @property
    def message(self) -> str:
        return self.attrs.get("message", "")

    @property
    def symmetry_factor(self) -> float:
        return float(self.attrs.get("symmetry_factor", 1.0))

    def mass_balance(self) -> dict:
        """Target (or body) mass in elements, particles and lost, first and last sample."""
        history = self.history
        parts = [name for name in ("target_mass", "sph_mass", "lost_mass") if name in history]
        if not parts or len(history[parts[0]]) == 0:
            return {}
        initial = sum(float(history[name][0]) for name in parts)
        final = {name: float(history[name][-1]) for name in parts}
        total = sum(final.values())
        kept = total - final.get("lost_mass", 0.0)
        return {
            "initial": initial,
            **{f"final_{name}": value for name, value in final.items()},
            "final_total": total,
            "relative_change": (total - initial) / initial if initial else 0.0,
            "kept_fraction": kept / initial if initial else 0.0,
        }


def load(path: str | os.PathLike) -> Result:
    """Reads the history, summary, spec and root attributes of a result file."""
    import h5py

    with h5py.File(path, "r") as file:
        attrs = {name: _plain(value) for name, value in file.attrs.items()}
        history = {}
        if "history" in file:
            for name, dataset in file["history"].items():
                if isinstance(dataset, h5py.Dataset):
                    history[name] = np.asarray(dataset[()], dtype=float)
        summary = {}
        if "summary" in file:
            summary = {name: _plain(value) for name, value in file["summary"].attrs.items()}
    spec = {}
    if attrs.get("spec_json"):
        try:
            spec = json.loads(attrs["spec_json"])
        except ValueError:
            spec = {}
    return Result(path=os.fspath(path), history=history, summary=summary, spec=spec, attrs=attrs)


def load_campaign(out_dir):
    """One row per point of a campaign directory (a pandas.DataFrame); see crater.campaign."""
    from .campaign import load_campaign as load

    return load(out_dir)
