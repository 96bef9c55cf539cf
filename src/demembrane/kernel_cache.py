"""Keep numba's disk cache of the compiled kernels consistent with their sources.

numba checks a cached function against the file that defines it only.  A kernel that
calls a compiled helper of another file (`membrane.stepping.verlet` calls
`membrane.tangents`, `membrane.kernels`, `membrane.mass` and `materials.kernels`) keeps
the helper's old code in its cached machine code: after an edit, a `git pull` into an
editable install, or a new version whose file of the caller is unchanged, numba would
load a stale kernel and run the old helper, with no error.

`check` hashes the sources of every module with compiled kernels (`KERNEL_PACKAGES`,
files that use ``cache=True``) and compares the hash with a stamp file in each folder
where numba caches them: beside the modules (``__pycache__``), and under
``NUMBA_CACHE_DIR`` when that is set.  Where the stamp differs, the package's cached
kernels there (``*.nbi``, ``*.nbc``) are deleted, so they are compiled anew, and the new
stamp is written.  It runs once per process, on ``import demembrane``; reading and
hashing the sources takes about a millisecond.  (numba's user-wide fallback folder, used
where the package folder is not writable, is not covered.)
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


def cache_folders(root: Path) -> list[Path]:
    """Where numba caches the kernels of the packages under `root`: each package's
    ``__pycache__``, and its mirror under ``NUMBA_CACHE_DIR`` when that is set."""
    folders = [root / pkg / "__pycache__" for pkg in KERNEL_PACKAGES]
    user = os.environ.get("NUMBA_CACHE_DIR")
    if user:
        for pkg in KERNEL_PACKAGES:
            src = (root / pkg).resolve()
            folders.append(Path(user) / src.relative_to(src.anchor))
    return folders


def purge_stale(folder: Path, digest: str) -> bool:
    """Delete the cached kernels in `folder` unless its stamp is `digest`, then write
    the stamp; True if anything was deleted.  A folder that does not exist, or cannot be
    written, is left alone (numba then compiles, or caches elsewhere)."""
    stamp = folder / STAMP
    try:
        if not folder.is_dir() or (stamp.is_file() and stamp.read_text() == digest):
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
    return [f for f in cache_folders(root) if purge_stale(f, digest)]
