"""lt3b: low-thrust minimum-time transfers in the Earth-Moon CR3BP (GTO to L1 halo).

Everything lives in the C++ extension _lt3b; this file only re-exports it (python/README.md).
"""

from ._lt3b import *  # noqa: F401,F403
from ._lt3b import __doc__  # noqa: F401
