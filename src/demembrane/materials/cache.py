"""The folder of generated modules (formula materials and their compiled stepping), and
loading them.

Generated source is written to a per-user cache folder under a name keyed by a hash of
the source, and imported from there, so numba's own disk cache (beside the file) makes each
compilation a one-off per source and machine.  The folder is ``$DEMEMBRANE_CACHE`` or
``$XDG_CACHE_HOME`` (default ``~/.cache``) + ``demembrane/materials``, or a private (0700)
folder in the temporary directory where that is not writable.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import stat
import sys
import tempfile
from pathlib import Path
from types import ModuleType

from ..errors import InputError


def _cache_dir() -> Path:
    base = os.environ.get("DEMEMBRANE_CACHE") or os.environ.get("XDG_CACHE_HOME")
    root = Path(base) if base else Path.home() / ".cache"
    path = root / "demembrane" / "materials"
    try:
        path.mkdir(parents=True, exist_ok=True)
        probe = path / ".probe"
        probe.write_text("")
        probe.unlink()
    except OSError:
        path = _private_temp_dir()
    return path


def _private_temp_dir() -> Path:
    """A per-user folder in the temporary directory, mode 0700 (the code there is executed)."""
    uid = os.getuid() if hasattr(os, "getuid") else 0
    path = Path(tempfile.gettempdir()) / f"demembrane-materials-{uid}"
    path.mkdir(mode=0o700, exist_ok=True)
    st = path.lstat()
    if (
        not stat.S_ISDIR(st.st_mode)
        or (hasattr(os, "getuid") and st.st_uid != uid)
        or st.st_mode & 0o022
    ):
        raise InputError(
            f"the material cache {path} is not a private folder; set DEMEMBRANE_CACHE "
            "to a folder of your own"
        )
    return path


def load_module(src: str, stem: str) -> ModuleType:
    """The module of source `src`, written once to the cache folder as ``{stem}_{hash}.py``
    and imported (once per process) as ``demembrane_user_{stem}_{hash}``."""
    key = hashlib.sha256(src.encode()).hexdigest()[:16]
    modname = f"demembrane_user_{stem}_{key}"
    if modname in sys.modules:
        return sys.modules[modname]
    path = _cache_dir() / f"{stem}_{key}.py"
    try:
        current = path.read_text() if path.exists() else None
    except (OSError, UnicodeDecodeError):
        current = None
    if current != src:  # absent, or not what we generated: (re)write it
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(src)
        os.replace(tmp, path)
    spec = importlib.util.spec_from_file_location(modname, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    sys.modules[modname] = mod
    return mod
