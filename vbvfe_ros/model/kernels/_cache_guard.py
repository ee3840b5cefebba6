"""Stale compiled kernels: numba keys a function's on-disk cache on the source of its own file
only, but a cached kernel holds the code of every kernel it calls, from any file (numba's
documented limit: "Cache invalidation fails to recognize changes in functions defined in a
different file", numba issue #1833).  A checkout updated in place (``pip install -e`` then a
pull, ``colcon build --symlink-install``) could so run a caller compiled against an old
callee: wrong numbers, no error.  refresh() drops every kernel's cache entries when the
kernels' sources as a whole differ from those the cache was built from (a digest kept beside
the cache), before any kernel is compiled or loaded.  Nothing here is a kernel."""
import hashlib
import os

from numba.core.dispatcher import Dispatcher

STAMP = "vbvfe-kernels.sha256"


def sources_digest(modules):
    """sha256 of the modules' sources (file names and contents, in the order given)."""
    h = hashlib.sha256()
    for mod in modules:
        path = mod.__file__
        h.update(os.path.basename(path).encode())
        with open(path, "rb") as f:
            h.update(hashlib.sha256(f.read()).digest())
    return h.hexdigest()


def dispatchers(modules):
    """The cached numba dispatchers defined in the modules (each once)."""
    out = {}
    for mod in modules:
        for obj in vars(mod).values():
            if isinstance(obj, Dispatcher) and obj.py_func.__module__ == mod.__name__:
                out[id(obj)] = obj
    return list(out.values())


def _cache_path(disp):
    cache = getattr(disp, "_cache", None)
    return getattr(cache, "_cache_path", None)


def refresh(modules):
    """Drop the cache entries of every kernel of the modules unless the digest beside their
    cache is that of today's sources; then record today's.  Returns the
    number of kernels whose entries were dropped (0: the cache was current, or there is none
    to keep: caching off, or a cache directory this process cannot write, where numba
    cannot save either)."""
    disps = [d for d in dispatchers(modules) if _cache_path(d)]
    if not disps:
        return 0
    digest = sources_digest(modules)
    stamps = {os.path.join(_cache_path(d), STAMP) for d in disps}
    current = True
    for path in stamps:
        try:
            with open(path, encoding="ascii") as f:
                current = current and f.read().strip() == digest
        except (OSError, ValueError):
            current = False
    if current:
        return 0
    dropped = 0
    try:
        for d in disps:
            index = getattr(getattr(d._cache, "_cache_file", None), "_index_path", None)
            if index is None or os.path.exists(index):
                d._cache.flush()                   # an empty index: every entry stale
                dropped += 1
        for path in stamps:                        # after the flush: a reader that sees
            tmp = f"{path}.{os.getpid()}"          # the new digest sees no old entry
            with open(tmp, "w", encoding="ascii") as f:
                f.write(digest + "\n")
            os.replace(tmp, path)
    except OSError:
        pass                                       # unwritable: numba cannot save either
    return dropped
