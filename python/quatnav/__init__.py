"""quatnav: attitude math in the VectorNav convention (application note AN002).

Quaternions are scalar-last ``[x, y, z, w]`` with identity ``[0, 0, 0, 1]``; the
direction cosine matrix ``C`` maps reference-frame (NED) vectors to body-frame
vectors, ``v_body = C @ v_ref``; yaw, pitch and roll are the 3-2-1 sequence, in
radians unless ``degrees=True``. See docs/CONVENTIONS.md.
"""

import importlib
from typing import Any

# The package's public names are those of its modules' __all__, each declared once there.
from . import _attitude, _euler, _jacobians, _kinematics, _operations, _threads, _uncertainty
from ._attitude import *
from ._euler import *
from ._jacobians import *
from ._kinematics import *
from ._operations import *
from ._threads import *
from ._uncertainty import *

__version__ = "0.1.0"

#: Names whose module loads on first use, with the log readers it needs, so that
#: ``import quatnav`` stays quick (a test checks them against that module's __all__).
_ON_FIRST_USE = {"View": "_view", "view": "_view"}

__all__ = [
    *_attitude.__all__,
    *_euler.__all__,
    *_jacobians.__all__,
    *_kinematics.__all__,
    *_operations.__all__,
    *_threads.__all__,
    *_uncertainty.__all__,
    *_ON_FIRST_USE,
]


def __getattr__(name: str) -> Any:
    if name not in _ON_FIRST_USE:
        raise AttributeError(f"module 'quatnav' has no attribute {name!r}")
    return getattr(importlib.import_module(f".{_ON_FIRST_USE[name]}", __name__), name)
