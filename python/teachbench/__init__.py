"""teachbench as a Python library: scenes, DMPs, the three workflows, replays
and recordings, computed by the engine itself (the same functions the
`teachbench` command line calls, so every result equals its CLI twin).

    import teachbench as tb
    sim = tb.Simulation("bed_bathing")
    sim.step(2000)                       # 2 s at 1 ms
    sim.state_hash()                     # as `teachbench sim bed_bathing --seconds 2 --json`
    dmp = tb.Dmp.learn(t, y, bases=50)   # t (N,) s, y (N, D)
    res = tb.bed_bathing.run(tau=2)      # as `teachbench dmp run --tau 2 --json`

Units are SI (m, rad, s, N) unless a name says otherwise. Bad input raises
teachbench.Error (a ValueError) with the command line's one-line message.
Long calls release the GIL, take progress= and stop on Ctrl-C.
docs/python.md is the walk-through.
"""

import atexit as _atexit
import sys as _sys

from . import _core
from ._core import (
    Dmp,
    Error,
    Recording,
    RunFailed,
    Simulation,
    __version__,
    ami,
    bed_bathing,
    replay,
    skeleton,
    teachme,
)

# `import teachbench.ami` and help(teachbench.ami) work like any submodule's.
for _name in ("ami", "bed_bathing", "skeleton", "teachme"):
    _module = getattr(_core, _name)
    _module.__name__ = __name__ + "." + _name
    _sys.modules[__name__ + "." + _name] = _module
for _type in (Dmp, Recording, Simulation):
    _type.__module__ = __name__
skeleton.Clip.__module__ = __name__ + ".skeleton"
Error.__module__ = __name__

# sim.render's GL context lives on a thread of its own; end it before the
# interpreter tears down.
_atexit.register(_core._stop_render_thread)

__all__ = [
    "Dmp",
    "Error",
    "Recording",
    "RunFailed",
    "Simulation",
    "__version__",
    "ami",
    "bed_bathing",
    "replay",
    "skeleton",
    "teachme",
]
