# teachbench.bed_bathing: workflow B's four wipe motions (`teachbench dmp run`).
from os import PathLike
from typing import Any, Callable, Optional, Union

_Path = Union[str, PathLike[str]]

def run(*, tau: float = 2.0, arm: Optional[str] = None, physics: str = "full", zones: Optional[_Path] = None,
        out: Optional[_Path] = None, overwrite: bool = False, scene: Optional[_Path] = None,
        session: Optional[_Path] = None, force_limit: float = 10.0, compliance: bool = True,
        approach: bool = True, demo: Optional[_Path] = None, pairs: Optional[_Path] = None,
        forcing: str = "gaussian", bases: int = 4, orientation: str = "quaternion", align_demo: bool = True,
        skin_stiffness: Optional[float] = None, skin_damping: Optional[float] = None,
        progress: Optional[Callable[[float], Any]] = None) -> dict[str, Any]: ...
