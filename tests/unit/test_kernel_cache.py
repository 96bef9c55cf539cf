"""numba's cache of a kernel follows the kernel's own file only: a cached
`stepping.verlet` kept the old `tangents.tangent_kick` after tangents.py was edited (seen
while working on issue 17: the monodromy came out bit-identical to the old code's).
`kernel_cache.check` purges the cached kernels when any kernel source changes."""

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


def test_the_numba_cache_dir_mirror_is_checked_too(tmp_path, monkeypatch):
    root, user = tmp_path / "pkg", tmp_path / "numba"
    _fake_package(root)
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(user))
    src = (root / "membrane").resolve()
    mirror = user / src.relative_to(src.anchor)
    mirror.mkdir(parents=True)
    (mirror / "stepping.verlet-125.py311.nbi").write_bytes(b"old")
    purged = kernel_cache.check(root)
    assert mirror in purged and not (mirror / "stepping.verlet-125.py311.nbi").exists()
    assert (mirror / kernel_cache.STAMP).read_text() == kernel_cache.sources_digest(root)


def test_the_installed_package_is_stamped_with_its_own_sources():
    root = Path(demembrane.__file__).parent
    digest = kernel_cache.sources_digest(root)
    stamp = root / "membrane" / "__pycache__" / kernel_cache.STAMP
    if stamp.parent.is_dir():  # import demembrane ran the check
        assert stamp.read_text() == digest
    assert kernel_cache.check(root) == []  # nothing stale right after the import
