"""Type stubs of the compiled core (crates/py). Kept honest by ``mypy.stubtest``."""

import os
from collections.abc import Mapping, Sequence
from typing import Any, ClassVar, TypeAlias, final

import numpy as np
import numpy.typing as npt

__version__: str

_Frame: TypeAlias = npt.NDArray[np.uint8] | npt.NDArray[np.float32]

@final
class LgmdParams:
    """Parameters of the LGMD pipeline (immutable; change with :meth:`replace`).

    Grey-level units (0–255) for ``threshold``, ``t_de`` and ``ffi_threshold``.
    Fields: ``kernel`` (odd square 3×3..9×9, centre 0, seed 000 eq. 2–3), ``w_i``
    (W_I, eq. 5), ``threshold`` (T_r, eq. 6), ``persistence`` (p_i of Yue & Rind
    2006 eq. 1), ``grouping`` with ``delta_c``, ``c_w``, ``c_de``, ``t_de``,
    ``ffi_threshold`` (T_FFI or None), ``spike_threshold`` (T_sp or None), ``n_ts``.
    """

    PRESETS: ClassVar[list[str]]
    def __new__(cls, **fields: Any) -> LgmdParams: ...
    @staticmethod
    def cizek2017(**overrides: Any) -> LgmdParams:
        """Seed 000 eqs. (1)–(8): 5×5 kernel of eq. (3), W_I = 0.4, T_r = 10, no FFI."""
    @staticmethod
    def yue_rind_binocular(**overrides: Any) -> LgmdParams:
        """Seed 001 §II.A: 3×3 kernel (0.25 direct, 0.125 diagonal), W_I = 0.3, T_r = 15."""
    @staticmethod
    def yue_rind2006(**overrides: Any) -> LgmdParams:
        """Yue & Rind (2006): persistence, grouping, FFI (T_FFI = 10), spikes (T_sp = 0.78)."""
    @staticmethod
    def preset(name: str, **overrides: Any) -> LgmdParams: ...
    def replace(self, **overrides: Any) -> LgmdParams: ...
    def to_dict(self) -> dict[str, Any]: ...
    @property
    def preset_name(self) -> str: ...
    @property
    def kernel(self) -> npt.NDArray[np.float32]: ...
    @property
    def w_i(self) -> float: ...
    @property
    def threshold(self) -> float: ...
    @property
    def persistence(self) -> list[float]: ...
    @property
    def grouping(self) -> bool: ...
    @property
    def delta_c(self) -> float: ...
    @property
    def c_w(self) -> float: ...
    @property
    def c_de(self) -> float: ...
    @property
    def t_de(self) -> float: ...
    @property
    def ffi_threshold(self) -> float | None: ...
    @property
    def spike_threshold(self) -> float | None: ...
    @property
    def n_ts(self) -> int: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...

@final
class Lgmd:
    """One LGMD looming detector (seed 000 eqs. 1–8; Yue & Rind 2006 with its preset).

    ``step`` takes a 2-D uint8 or float32 frame of the constructor's shape, in
    grey levels, and returns u_f = 1/(1 + exp(−U_f/n_cell)) (eq. 8); the first
    frame returns 0.5.
    """

    def __new__(cls, height: int, width: int, params: LgmdParams | None = None) -> Lgmd: ...
    def step(self, frame: _Frame) -> float: ...
    def reset(self) -> None: ...
    def layers(self) -> dict[str, npt.NDArray[np.float32]]:
        """Last ``P``, ``I``, ``S`` (before T_r) and, with grouping, ``G`` as (H, W) arrays."""
    @property
    def excitation(self) -> float:
        """U_f of the last step (eq. 7), or Σ|G̃| with grouping; 0 when FFI suppressed it."""
    @property
    def output(self) -> float: ...
    @property
    def ffi(self) -> float:
        """F_f = Σ|P_{f−1}|/n_cell of the last step; 0 without an FFI threshold."""
    @property
    def spike(self) -> bool: ...
    @property
    def collision(self) -> bool: ...
    @property
    def frames_seen(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def width(self) -> int: ...
    @property
    def params(self) -> LgmdParams: ...

@final
class BinocularLgmd:
    """Two LGMDs on the left columns ``[0, hw)`` and right columns ``[W − hw, W)`` of
    one frame, hw = round(W·(1 + overlap)/2) (seed 000 §4: overlap 0.10)."""

    def __new__(
        cls, height: int, width: int, params: LgmdParams | None = None, overlap: float = 0.10
    ) -> BinocularLgmd: ...
    def step(self, frame: _Frame) -> tuple[float, float]: ...
    def reset(self) -> None: ...
    def layers(
        self,
    ) -> tuple[dict[str, npt.NDArray[np.float32]], dict[str, npt.NDArray[np.float32]]]: ...
    @property
    def excitation(self) -> tuple[float, float]: ...
    @property
    def output(self) -> tuple[float, float]: ...
    @property
    def half_width(self) -> int: ...
    @property
    def overlap(self) -> float: ...
    @property
    def height(self) -> int: ...
    @property
    def width(self) -> int: ...
    @property
    def params(self) -> LgmdParams: ...

@final
class LgmdBatch:
    """N independent LGMDs stepped on an (N, H, W) stack in one call, parallel over cores."""

    def __new__(
        cls, n: int, height: int, width: int, params: LgmdParams | None = None
    ) -> LgmdBatch: ...
    def step(
        self, frames: npt.NDArray[np.uint8] | npt.NDArray[np.float32]
    ) -> npt.NDArray[np.float64]: ...
    def reset(self) -> None: ...
    @property
    def excitation(self) -> npt.NDArray[np.float64]: ...
    @property
    def height(self) -> int: ...
    @property
    def width(self) -> int: ...
    @property
    def params(self) -> LgmdParams: ...
    def __len__(self) -> int: ...

# --- LSTM (crates/lstm) ---------------------------------------------------------

_FloatArray: TypeAlias = npt.NDArray[np.float64]
_FloatInput: TypeAlias = npt.NDArray[np.float64] | npt.NDArray[np.float32]

@final
class Lstm:
    """One LSTM layer with a Linear(H → O) head (seed 000 §3.3), PyTorch layout.

    Gates ordered (i, f, g, o): a = W_ih x + b_ih + W_hh h + b_hh; i, f, o = σ(·),
    g = tanh(·); c' = f⊙c + i⊙g; h' = o⊙tanh(c'); y = act(W h' + b) with act
    ``sigmoid`` (seed 000 eq. 10), ``identity`` or ``softmax``. Computed in float64;
    float32 input is converted. Random init as PyTorch's: U(−1/√H, 1/√H) from ``seed``.
    """

    PARAMETER_NAMES: ClassVar[list[str]]
    def __new__(
        cls,
        input_size: int,
        hidden_size: int,
        output_size: int = 1,
        head_activation: str = "sigmoid",
        seed: int = 0,
    ) -> Lstm: ...
    @staticmethod
    def load(path: str | os.PathLike[str]) -> Lstm:
        """Read a weights ``.npz`` (keys of a PyTorch state dict plus ``head_activation``);
        ``OSError`` if missing, ``ValueError`` naming the problem if invalid."""
    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the weights ``.npz`` at exactly ``path`` (float64 tensors)."""
    @staticmethod
    def from_state_dict(state: Mapping[str, Any], head_activation: str = "sigmoid") -> Lstm:
        """From ``nn.LSTM`` + ``head`` Linear tensors (torch tensors or arrays)."""
    def state_dict(self) -> dict[str, _FloatArray]: ...
    def step(self, x: _FloatInput | Sequence[float]) -> _FloatArray:
        """One step on ``x`` (input_size,); returns y (output_size,), keeps the state."""
    def forward(self, inputs: _FloatInput) -> _FloatArray:
        """(T, input_size) → (T, output_size), continuing from the current state."""
    def forward_batch(
        self, inputs: _FloatInput, h0: _FloatInput | None = None, c0: _FloatInput | None = None
    ) -> _FloatArray:
        """(B, T, input_size) → (B, T, output_size), each sequence from its own state
        (``h0``, ``c0``: (B, hidden_size), zeros if None); the model's state is untouched."""
    def reset(self) -> None: ...
    @property
    def state(self) -> tuple[_FloatArray, _FloatArray]:
        """(h, c) copies."""
    def set_state(
        self, h: _FloatInput | Sequence[float], c: _FloatInput | Sequence[float]
    ) -> None: ...
    def parameters(self) -> _FloatArray:
        """Flat copy of all parameters, tensors in ``PARAMETER_NAMES`` order, row-major."""
    def set_parameters(self, theta: _FloatInput | Sequence[float]) -> None: ...
    def loss(
        self,
        inputs: Sequence[_FloatInput],
        targets: Sequence[_FloatInput],
        loss: str = "mse",
        parallel: bool = True,
    ) -> float:
        """Mean loss over every sample, each (T_k, ·) sequence run from the zero state."""
    def loss_and_grad(
        self,
        inputs: Sequence[_FloatInput],
        targets: Sequence[_FloatInput],
        loss: str = "mse",
        parallel: bool = True,
    ) -> tuple[float, _FloatArray]:
        """Mean loss (``mse`` or, for softmax heads, ``cross_entropy``) and its
        gradient w.r.t. ``parameters()`` by full-length BPTT."""
    def copy(self) -> Lstm: ...
    def __copy__(self) -> Lstm: ...
    def __deepcopy__(self, _memo: Any) -> Lstm: ...
    @property
    def input_size(self) -> int: ...
    @property
    def hidden_size(self) -> int: ...
    @property
    def output_size(self) -> int: ...
    @property
    def head_activation(self) -> str: ...
    @property
    def n_parameters(self) -> int: ...
    @property
    def simd(self) -> str:
        """Kernel variant in use: ``"avx2+fma"`` or ``"generic"``."""
