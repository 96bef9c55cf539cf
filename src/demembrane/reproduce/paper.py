"""What the paper states (Zhu, Cai & Suo 2010), against which `reproduce` compares, and the
cases its figures use."""

#: The paper's §4 values (λ0 = 3, pA/(μH) = 0.1, εΦ²/(μH²) = 0.01).
PAPER_S4 = [2.3, 3.7, 5.2, 6.7, 8.2, 9.7, 11.2]
#: §7: computed by the paper and measured by Fox (2007), VHB 4905 at 80 Pa.
PAPER_S7_HZ = {1: 58.7, 3: 135.1, 5: 211.9}
FOX_S7_HZ = {1: 70.0, 3: 130.0, 5: 205.0}
#: Fig. 13: AC frequencies (Hz) and the paper's reading of each response.
FIG13 = {
    "a": (29.0, "harmonic"),
    "b": (14.0, "superharmonic"),
    "c": (66.0, "harmonic"),
    "d": (56.0, "subharmonic"),
}
#: The paper's reading of its Fig. 11 cases (§6): Ω ≈ ω1, ω1/2, ω3, 2ω1.
FIG11_PAPER = {"a": "harmonic", "b": "superharmonic", "c": "harmonic", "d": "subharmonic"}
#: The paper's case of §§4–6, normalised (docs/model.md): λ0, P, φdc, φac.
PAPER_CASE = dict(prestretch=3.0, pressure=0.1, voltage=0.1, ac=0.01)
#: The viscoelastic set of the beyond-the-paper Fig. 13.
VISCO_SOURCE = "Wang et al. (2016) three-branch VHB set, as quoted in issue 8"
