# teachbench.ami: workflow C's Fourier fit, DTW and factor adaptation (`teachbench ami`).
from os import PathLike
from typing import Any, Callable, Optional, Sequence, Union

import numpy.typing as npt

_Path = Union[str, PathLike[str]]
_Data = Union[_Path, npt.ArrayLike]

def fit(data: _Data, *, joint: Optional[str] = None, harmonics: int = 0, out: Optional[_Path] = None,
        t: Optional[npt.ArrayLike] = None, joints: Optional[Sequence[str]] = None) -> dict[str, Any]: ...
def dtw(a: _Data, b: _Data, *, cost: str = "abs", window: Optional[int] = None,
        column: Optional[str] = None) -> dict[str, Any]: ...
def adapt(default: _Data, person: _Data, *, method: str = "fast", episodes: int = 300, seed: int = 1,
          joint: Optional[str] = None, mode: str = "adaptive", rule: Optional[_Path] = None, cost: str = "abs",
          harmonics: int = 0, scene: str = "zeno_ami", person_arm: Optional[str] = None,
          skeleton_trim: float = 0.0, alpha_range: Optional[tuple[float, float]] = None,
          w_range: Optional[tuple[float, float]] = None, out: Optional[_Path] = None,
          progress: Optional[Callable[[float], Any]] = None) -> dict[str, Any]: ...
