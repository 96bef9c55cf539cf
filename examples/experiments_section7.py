"""The comparisons with experiments of §7: p–v curves of VHB 4910 at 0, 2 and 4 kV
(Fig. 12; the paper does not list its voltages), the VHB 4905 frequencies and the
electrode-mass effect, the Φdc = 0 responses at 29, 14, 66 and 56 Hz (Fig. 13), and the
voltage tuning of flat Sylgard membranes (Fig. 14, assumed parameters: see the presets).

Run: python examples/experiments_section7.py [OUT_DIR] [--quick]
"""

from __future__ import annotations

import sys
from pathlib import Path

from demembrane.reproduce.figures import build_and_save
from demembrane.reproduce.frequencies import section7_frequencies


def main(out_dir: str | Path = ".", quick: bool = False) -> dict:
    """Build Fig. 12, Fig. 13, Fig. 14, save them as PNG in `out_dir`, return their key numbers."""
    numbers = build_and_save(["fig12", "fig13", "fig14"], out_dir, quick)
    numbers["section7"] = section7_frequencies()
    return numbers


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--quick"]
    for name, nums in main(args[0] if args else ".", "--quick" in sys.argv).items():
        print(name, nums)
