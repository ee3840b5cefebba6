"""Numba's compilations while a block runs: a line before the first, the time they took.

The kernels are compiled with `cache=True`: the first start compiles them (two to three
minutes on a 2-core machine), later starts load them from the on-disk cache in a second.
numba announces each compilation with a "numba:compile" event (its event API), which is
sent only when a function is compiled, not when it is loaded from the cache: so the first
such event says the cache is cold, at no cost.  No ROS here.
"""
import time


class CompileWatch:
    """Counts numba's compilations of cached functions while installed (a `with` block).

    ``on_first()`` is called as the first one starts; after the block, ``count`` is the number
    of functions compiled and ``seconds`` the wall time from the first one's start to the end
    of the block (0 if none).  Functions compiled without `cache=True` are not counted: they
    are compiled at every start, whatever is on disk."""

    def __init__(self, on_first=None, clock=time.monotonic):
        self.on_first = on_first
        self.clock = clock
        self.count = 0
        self.names = []
        self.seconds = 0.0
        self._started = None
        self._depth = 0
        self._listener = None

    def _start(self, dispatcher):
        self._depth += 1
        if self._depth > 1 or not _cached(dispatcher):
            return                   # a function compiled for the one being compiled
        self.count += 1
        self.names.append(getattr(getattr(dispatcher, "py_func", None), "__name__", "?"))
        if self._started is None:
            self._started = self.clock()
            if self.on_first is not None:
                self.on_first()

    def _end(self):
        self._depth = max(self._depth - 1, 0)

    def __enter__(self):
        try:
            from numba.core import event
        except ImportError:          # pragma: no cover - numba is a dependency
            return self
        watch = self

        class _Listener(event.Listener):
            def on_start(self, ev):
                watch._start((ev.data or {}).get("dispatcher"))

            def on_end(self, ev):
                watch._end()

        self._listener = _Listener()
        event.register("numba:compile", self._listener)
        return self

    def __exit__(self, *exc):
        if self._listener is not None:
            from numba.core import event
            event.unregister("numba:compile", self._listener)
            self._listener = None
        if self._started is not None:
            self.seconds = self.clock() - self._started
        return False


def _cached(dispatcher):
    """Whether a dispatcher caches on disk (njit(cache=True)); True when it cannot be told."""
    try:
        from numba.core.caching import NullCache
    except ImportError:              # pragma: no cover - another numba layout
        return True
    return not isinstance(getattr(dispatcher, "_cache", None), NullCache)
