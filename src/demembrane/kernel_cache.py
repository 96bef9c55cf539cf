"""Keep numba's disk cache of the compiled kernels consistent with their sources.

numba checks a cached function against the file that defines it only.  A kernel that
calls a compiled helper of another file (`membrane.stepping.verlet` calls
`membrane.tangents`, `membrane.kernels`, `membrane.mass` and `materials.kernels`) keeps
the helper's old code in its cached machine code: after an edit, a `git pull` into an
editable install, or a new version whose file of the caller is unchanged, numba would
load a stale kernel and run the old helper, with no error.

`check` hashes the sources of every module with compiled kernels (`KERNEL_PACKAGES`,
files that use ``cache=True``) and compares the hash with a stamp file in each folder
where numba caches them (`cache_folders`: beside the modules in ``__pycache__``, under
``NUMBA_CACHE_DIR``, and numba's user-wide folder).  Where the stamp differs, the
package's cached kernels there (``*.nbi``, ``*.nbc``) are deleted, so they are compiled
anew, and the new stamp is written.  It runs once per process, on ``import demembrane``;
reading and hashing the sources takes about a millisecond.  A process that keeps running
on older sources (edited after it started) can still write a kernel of those sources
under the new stamp; the next change of a kernel source purges it.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

#: The subpackages whose modules hold numba kernels cached on disk.
KERNEL_PACKAGES = ("materials", "membrane", "solvers")
#: The stamp file, in each cache folder.
STAMP = "demembrane-kernels.stamp"


def sources_digest(root: Path) -> str:
    """A hash of the sources (names and bytes) of the kernel modules under `root`."""
    h = hashlib.sha256()
    for pkg in KERNEL_PACKAGES:
        for path in sorted((root / pkg).glob("*.py")):
            text = path.read_bytes()
            if b"cache=True" in text:
                h.update(f"{pkg}/{path.name}\0".encode())
                h.update(text)
    return h.hexdigest()[:24]


def numba_subpath(package: Path) -> str:
    """The folder numba caches the kernels of the modules in `package` under, inside
    ``NUMBA_CACHE_DIR`` or its user-wide cache: ``<name>_<sha1 of the absolute path>``
    (numba's ``_CacheLocator.get_suitable_cache_subpath``, restated so that numba need
    not be imported; tests/unit/test_kernel_cache.py checks it against numba's own)."""
    folder = os.path.dirname(os.path.abspath(package / "any.py"))
    return f"{os.path.split(folder)[-1]}_{hashlib.sha1(folder.encode()).hexdigest()}"


def cache_folders(root: Path) -> list[tuple[Path, bool]]:
    """Where numba may cache the kernels of the packages under `root`, each with whether
    to make it where it is missing: each package's ``__pycache__`` and its folder under
    ``NUMBA_CACHE_DIR`` when that is set (made: numba writes there); its folder in
    numba's user-wide cache (``$XDG_CACHE_HOME/numba``, default ``~/.cache/numba``),
    which numba uses where ``__pycache__`` is not writable (not made)."""
    folders = [(root / pkg / "__pycache__", True) for pkg in KERNEL_PACKAGES]
    user = os.environ.get("NUMBA_CACHE_DIR")
    wide = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "numba"
    for base, make in ([(Path(user), True)] if user else []) + [(wide, False)]:
        folders += [(base / numba_subpath(root / pkg), make) for pkg in KERNEL_PACKAGES]
    return folders


def purge_stale(folder: Path, digest: str, create: bool = False) -> bool:
    """Delete the cached kernels in `folder` unless its stamp is `digest`, then write
    the stamp; True if anything was deleted.  A folder that does not exist is made and
    stamped with `create` (else left alone: nothing is cached there); one that cannot be
    written is left alone (numba then compiles, or caches elsewhere)."""
    stamp = folder / STAMP
    try:
        if not folder.is_dir():
            if create:  # numba would make it on its first compile: stamped now, current
                folder.mkdir(parents=True, exist_ok=True)
                stamp.write_text(digest)
            return False
        if stamp.is_file() and stamp.read_text() == digest:
            return False
        stale = [p for pattern in ("*.nbi", "*.nbc") for p in folder.glob(pattern)]
        for p in stale:
            p.unlink(missing_ok=True)
        stamp.write_text(digest)
        return bool(stale)
    except OSError:
        return False


def check(root: Path | None = None) -> list[Path]:
    """Purge stale cached kernels (see the module doc); the folders purged."""
    root = Path(__file__).parent if root is None else root
    try:
        digest = sources_digest(root)
    except OSError:
        return []
    return [f for f, make in cache_folders(root) if purge_stale(f, digest, make)]
