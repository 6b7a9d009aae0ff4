"""quatnav: attitude math in the VectorNav convention (application note AN002).

Quaternions are scalar-last ``[x, y, z, w]`` with identity ``[0, 0, 0, 1]``; the
direction cosine matrix ``C`` maps reference-frame (NED) vectors to body-frame
vectors, ``v_body = C @ v_ref``; yaw, pitch and roll are the 3-2-1 sequence, in
radians unless ``degrees=True``. See docs/CONVENTIONS.md.
"""

# The package's public names are those of its modules' __all__, each declared once there.
from . import _attitude, _euler, _kinematics, _operations, _threads, _view
from ._attitude import *
from ._euler import *
from ._kinematics import *
from ._operations import *
from ._threads import *
from ._view import *

__version__ = "0.1.0"

__all__ = [
    *_attitude.__all__,
    *_euler.__all__,
    *_kinematics.__all__,
    *_operations.__all__,
    *_threads.__all__,
    *_view.__all__,
]
