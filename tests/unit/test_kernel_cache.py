"""numba's cache of a kernel follows the kernel's own file only: a cached
`stepping.verlet` kept the old `tangents.tangent_kick` after tangents.py was edited (seen
while working on issue 17: the monodromy came out bit-identical to the old code's).
`kernel_cache.check` purges the cached kernels when any kernel source changes."""

import os
import subprocess
import sys
from pathlib import Path

import demembrane
from demembrane import kernel_cache


def _fake_package(root: Path) -> dict:
    """A package tree with one kernel module per kernel package and cached files."""
    files = {}
    for pkg in kernel_cache.KERNEL_PACKAGES:
        (root / pkg / "__pycache__").mkdir(parents=True)
        (root / pkg / "k.py").write_text("@nb.njit(cache=True)\ndef f(): pass\n")
        (root / pkg / "plain.py").write_text("x = 1\n")
        files[pkg] = [
            root / pkg / "__pycache__" / n for n in ("k.f-1.py311.nbi", "k.f-1.py311.1.nbc")
        ]
        for p in files[pkg]:
            p.write_bytes(b"compiled")
    return files


def test_stale_kernels_are_purged_when_a_kernel_source_changes(tmp_path, monkeypatch):
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    files = _fake_package(tmp_path)
    # no stamp yet (a cache of unknown provenance): purged, stamped
    assert len(kernel_cache.check(tmp_path)) == len(kernel_cache.KERNEL_PACKAGES)
    assert not any(p.exists() for ps in files.values() for p in ps)
    for ps in files.values():  # compiled anew against these sources
        for p in ps:
            p.write_bytes(b"compiled")
    assert kernel_cache.check(tmp_path) == []  # same sources: kept
    assert all(p.exists() for ps in files.values() for p in ps)
    (tmp_path / "solvers" / "plain.py").write_text("x = 2\n")  # not a kernel module
    assert kernel_cache.check(tmp_path) == []
    # a helper kernel of one package changes: every package's cache goes (a kernel of
    # another package may have compiled it in)
    (tmp_path / "membrane" / "k.py").write_text("@nb.njit(cache=True)\ndef f(): return 1\n")
    assert len(kernel_cache.check(tmp_path)) == len(kernel_cache.KERNEL_PACKAGES)
    assert not any(p.exists() for ps in files.values() for p in ps)


COMPILE = "import sys; sys.path.insert(0, sys.argv[1]); import membrane.k as k; print(k.f(2.0))"
KERNEL = "import numba as nb\n\n@nb.njit(cache=True)\ndef f(x):\n    return {} * x\n"


def test_numbas_own_cache_dir_is_purged(tmp_path, monkeypatch):
    # a real numba cache under NUMBA_CACHE_DIR (the review found a hand-made mirror path
    # that numba never uses): compile a cached kernel there, change its source, check
    from numba.core.caching import _CacheLocator

    root, user = tmp_path / "pkg", tmp_path / "numba"
    _fake_package(root)
    (root / "membrane" / "__init__.py").write_text("")
    (root / "membrane" / "k.py").write_text(KERNEL.format(3.0))
    sub = kernel_cache.numba_subpath(root / "membrane")
    assert sub == _CacheLocator.get_suitable_cache_subpath(str(root / "membrane" / "k.py"))
    env = {**os.environ, "NUMBA_CACHE_DIR": str(user)}
    run = [sys.executable, "-c", COMPILE, str(root)]
    assert (
        subprocess.run(run, env=env, capture_output=True, text=True, check=True).stdout == "6.0\n"
    )
    cached = list((user / sub).glob("k.f-*.nbi"))
    assert cached  # numba cached it where kernel_cache looks
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(user))
    assert user / sub in kernel_cache.check(root)  # unstamped: purged
    assert not list((user / sub).glob("k.f-*"))
    subprocess.run(run, env=env, capture_output=True, text=True, check=True)
    assert kernel_cache.check(root) == []  # stamped, same sources: kept
    assert list((user / sub).glob("k.f-*.nbi"))
    (root / "membrane" / "k.py").write_text(KERNEL.format(5.0))  # the kernel changes
    assert user / sub in kernel_cache.check(root)
    assert not list((user / sub).glob("k.f-*"))


def test_a_missing_pycache_is_made_and_stamped(tmp_path, monkeypatch):
    # numba makes __pycache__ on its first compile; stamped beforehand, the kernels it
    # then writes are not purged by the next run (a second compile after a fresh install)
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    _fake_package(tmp_path)
    for pkg in kernel_cache.KERNEL_PACKAGES:
        for p in (tmp_path / pkg / "__pycache__").iterdir():
            p.unlink()
        (tmp_path / pkg / "__pycache__").rmdir()
    kernel_cache.check(tmp_path)
    stamp = tmp_path / "membrane" / "__pycache__" / kernel_cache.STAMP
    assert stamp.read_text() == kernel_cache.sources_digest(tmp_path)


def test_the_installed_package_is_stamped_with_its_own_sources():
    root = Path(demembrane.__file__).parent
    digest = kernel_cache.sources_digest(root)
    stamp = root / "membrane" / "__pycache__" / kernel_cache.STAMP
    if stamp.parent.is_dir():  # import demembrane ran the check
        assert stamp.read_text() == digest
    assert kernel_cache.check(root) == []  # nothing stale right after the import
