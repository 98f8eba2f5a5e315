# teachbench.teachme: workflow A's L_p2, pretraining and evaluation (`teachbench teachme`).
from os import PathLike
from typing import Any, Callable, Mapping, Optional, Sequence, Union

import numpy.typing as npt

from .skeleton import Clip

_Path = Union[str, PathLike[str]]
_Progress = Optional[Callable[[float], Any]]

def score(skeleton: Union[_Path, Clip], frame: int, q: Union[Mapping[str, float], npt.ArrayLike]) -> dict[str, Any]: ...
def pretrain(out: _Path, *, frames: int = 500000, seed: int = 1, eval_frames: int = 1000, overwrite: bool = False,
             progress: _Progress = None) -> dict[str, Any]: ...
def evaluate(models: _Path, *, clips: Optional[Sequence[_Path]] = None, eval_frames: int = 5000, seed: int = 1,
             progress: _Progress = None) -> dict[str, Any]: ...
