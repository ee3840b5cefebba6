"""Every kernel and slot of the model, re-exported from its module in ``model.kernels`` (the rest
of the package reads them as ``from . import _kernels as K``)."""
from .kernels._layout import *  # noqa: F401,F403
from .kernels._inputs import *  # noqa: F401,F403
from .kernels._mass import *  # noqa: F401,F403
from .kernels._vfe import *  # noqa: F401,F403
from .kernels._internal import *  # noqa: F401,F403
from .kernels._media import *  # noqa: F401,F403
from .kernels._rhs import *  # noqa: F401,F403
from .kernels._explicit import *  # noqa: F401,F403
from .kernels._galpha import *  # noqa: F401,F403
from .kernels._diagnostics import *  # noqa: F401,F403
from .kernels._loop import *  # noqa: F401,F403
from .kernels._helpers import *  # noqa: F401,F403
