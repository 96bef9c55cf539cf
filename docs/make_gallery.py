"""Regenerate the README gallery (small PNGs in docs/gallery/) from `reproduce --quick`.

Run: python docs/make_gallery.py
"""

from pathlib import Path

from demembrane.reports import save_figure
from demembrane.reproduce.figures import BUILDERS

OUT = Path(__file__).parent / "gallery"


def main():
    OUT.mkdir(exist_ok=True)
    for name, build in BUILDERS.items():
        (path,) = save_figure(build(True).figure, OUT, name, dpi=60)
        print(name, path.stat().st_size, "bytes")


if __name__ == "__main__":
    main()
