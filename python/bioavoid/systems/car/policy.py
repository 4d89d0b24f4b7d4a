"""Seed 003's policy: an LSTM over the last 5 states with a 2-way softmax head, P(L)
and P(R), run on :class:`bioavoid.Lstm`.

Spec 003 §3: ``nn.LSTM(23, 36)`` → ``nn.Linear(36, 2)`` → softmax on the last hidden
state; at step t the input is the last min(t + 1, 5) states, run from h0 = c0 = 0 on
every call (no recurrent state across steps: the memory is the 0.5 s window). Index 0
is P(L) (turn left, counter-clockwise), index 1 P(R).

The authors' state_dicts name their tensors ``lstm.*`` and ``linear.*``;
:func:`authors_policy` renames them to :class:`bioavoid.Lstm`'s ``weight_ih_l0`` …
``head.*`` and loads them as they are.
"""

from __future__ import annotations

import os
from collections import deque
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from bioavoid._lstm import Lstm

__all__ = [
    "AUTHORS_POLICIES",
    "STATE_SIZE",
    "WINDOW",
    "WindowPolicy",
    "authors_policy",
    "from_authors_state_dict",
    "shipped_folder",
    "shipped_policy",
]

#: The state vector's length (18 LIDAR ranges, goal distance and angle, x, y, θ).
STATE_SIZE = 23
#: States the policy sees at each step ("the past 5 states", §III).
WINDOW = 5
#: The authors' two trained policies (``authors/*.npz``).
AUTHORS_POLICIES = ("static_starting", "dynamic_obs")
_RENAME = {
    "lstm.weight_ih_l0": "weight_ih_l0",
    "lstm.weight_hh_l0": "weight_hh_l0",
    "lstm.bias_ih_l0": "bias_ih_l0",
    "lstm.bias_hh_l0": "bias_hh_l0",
    "linear.weight": "head.weight",
    "linear.bias": "head.bias",
}


def from_authors_state_dict(state: Mapping[str, Any]) -> Lstm:
    """An :class:`bioavoid.Lstm` with a softmax head from a state_dict named as the
    authors' (``lstm.*``, ``linear.*``); ValueError naming a missing or extra key."""
    missing = [k for k in _RENAME if k not in state]
    extra = [k for k in state if k not in _RENAME]
    if missing or extra:
        raise ValueError(
            f"state: expected the keys {sorted(_RENAME)}, "
            + (f"missing {missing[0]!r}" if missing else f"unexpected {extra[0]!r}")
        )
    return Lstm.from_state_dict({_RENAME[k]: v for k, v in state.items()}, "softmax")


def authors_policy(name: str) -> Lstm:
    """One of the authors' trained policies (:data:`AUTHORS_POLICIES`), as shipped."""
    if name not in AUTHORS_POLICIES:
        raise ValueError(f"name: expected one of {AUTHORS_POLICIES}, got {name!r}")
    path = Path(str(resources.files("bioavoid") / "systems" / "car" / "authors" / f"{name}.npz"))
    return load_authors_file(path)


def shipped_folder() -> Path:
    """The folder of the shipped policies (``weights/``) and their manifests."""
    return Path(str(resources.files("bioavoid") / "systems" / "car" / "weights"))


def shipped_policy(recipe: str = "bioavoid", seed: int = 0) -> Lstm:
    """A policy ``bioavoid train car`` made with a shipped recipe (``"bioavoid"``,
    which reads ``state="steering"`` on the ``paper`` preset, or ``"authors"``) from
    ``seed``; its model card is the ``.md`` beside it."""
    if recipe not in ("bioavoid", "authors"):
        raise ValueError(f"recipe: expected 'bioavoid' or 'authors', got {recipe!r}")
    path = shipped_folder() / f"car_{recipe}_s{seed}.npz"
    if not path.is_file():
        raise ValueError(f"seed: no shipped {recipe} policy of seed {seed} ({path.name})")
    return Lstm.load(path)


def load_authors_file(path: str | os.PathLike[str]) -> Lstm:
    """A policy from an ``.npz`` of the authors' state_dict arrays."""
    with np.load(path, allow_pickle=False) as archive:
        state = {k: archive[k] for k in archive.files}
    return from_authors_state_dict(state)


class WindowPolicy:
    """The policy as the authors run it (module docstring): :meth:`step` takes the
    newest state (23 values) and returns (P(L), P(R)) from the last :data:`WINDOW`
    states run from the zero state; :meth:`reset` forgets them."""

    def __init__(self, lstm: Lstm, window: int = WINDOW) -> None:
        if lstm.input_size != STATE_SIZE or lstm.output_size != 2:
            raise ValueError(
                f"lstm: expected {STATE_SIZE} inputs and 2 outputs, got {lstm.input_size} "
                f"and {lstm.output_size}"
            )
        if lstm.head_activation != "softmax":
            raise ValueError(f"lstm: expected a softmax head, got {lstm.head_activation!r}")
        if isinstance(window, bool) or not isinstance(window, int) or window < 1:
            raise ValueError(f"window: expected an integer >= 1, got {window!r}")
        self.lstm = lstm
        self.window = window
        self._states: deque[npt.NDArray[np.float64]] = deque(maxlen=window)

    def reset(self) -> None:
        self._states.clear()

    @property
    def states(self) -> npt.NDArray[np.float64]:
        """The window as the policy sees it, ``(len, 23)``, oldest first."""
        return np.array(self._states).reshape(-1, STATE_SIZE)

    def step(self, state: npt.ArrayLike) -> tuple[float, float]:
        s = np.asarray(state, dtype=np.float64)
        if s.shape != (STATE_SIZE,) or not np.all(np.isfinite(s)):
            raise ValueError(f"state: expected {STATE_SIZE} finite values, got shape {s.shape}")
        self._states.append(s)
        out = self.lstm.forward_batch(self.states[None, :, :])[0, -1]
        return float(out[0]), float(out[1])
