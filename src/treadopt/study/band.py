"""The g3 band of each design case, and what to do when the paper's band cannot work.

The paper (§2.3, Eq. 25) keeps a design's equivalent conicity within a band
around the best conicity of the optimal-conicity study, and takes the fixed
contact points Z1, Z2 of the parametric tread from the best conical tread.
The band is a proxy for the running-stability requirement: treads near the
conicity of the highest critical speed hunt last.  Two situations defeat the
proxy:

* the study's highest critical speed lies at the **edge** of the studied
  range (the optimum was not located; "near it" has no meaning beyond "as
  stable as required"), or
* no tread of a case **can reach** the band (its construction with the
  fixed points yields other conicities, or no tread at all).

:func:`case_band` then applies this rule (``band_rule = "auto"``):

1. The admissible cones are those whose conservative critical speed is at
   least ``stability_margin x speed`` (EN 14363 assesses running stability
   at 1.1 times the admissible speed).
2. Z1, Z2 come from the best cone; if the case cannot construct a single
   tread with them (g1/g2 everywhere in a 512-point Sobol sample of its
   box), from the admissible cone of the highest critical speed that lets
   it (the most stable contact geometry the tread family can realise), and
   failing that from the first other cone, by critical speed, that does.
3. The band is

   a. ``"paper"``: best +- ``conicity_band``, when the optimum is interior
      and the case reaches that band (the paper's rule, unchanged);
   b. ``"admissible"``: otherwise the conicities spanned by the run of
      admissible cones around the chosen cone, if the case reaches part of
      it (sampled): any conicity that is stable enough is allowed, and the
      objective - whose curving terms favour a higher conicity - chooses
      within it;
   c. ``"stability-check"``: if the case reaches none of it, or no cone is
      admissible, no conicity band: g3 is replaced by the requirement it
      stands for, checked directly - every Des1 / Des2 candidate must be
      stable to ``stability_margin x speed`` (:mod:`treadopt.study.selection`).

   With ``band_rule = "paper"`` rule (a) is applied always (the case may
   then end without a feasible design).
4. A case that cannot construct any tread with the points of any studied
   cone has nothing to optimise; it is reported as such.
6. With a tolerance set (the robust study, ``design.tolerance_setups``) a
   cone's points are taken only if the case builds, with them, a sample
   tread whose conicity is inside the band at **every** set-up of the set
   (checked on up to :data:`TOLERANCE_CHECKS` of the sample's in-band
   treads per cone, no simulation): rule 2's "constructible" becomes
   "feasible where the wheel runs".  The cones are tried in rule 2's order
   (the best, then the admissible ones by critical speed); a case none of
   whose cones passes keeps the rule-2 choice, and the GA then reports that
   no design is feasible.  Why: the flat centre of a tread built on a
   very-low-conicity cone's points loses its conicity at the widest
   flangeway of the set (gauge 1441 mm, back-to-back 1350 mm, 1:20: at most
   0.009 for every case-1 tread of a 64-point Sobol sample on the 0.032
   cone's points), while the 0.064 cone's points give case-1 treads that
   stay within 0.053-0.094 over all 36 set-ups (docs/robustness.md).
5. With rules b and c the MPGA's initial populations start from the
   sample's treads inside the band (up to one per population,
   :func:`seed_designs`; the rest random), and so does NSGA-II's single
   population (the same designs): case 2 builds a tread in
   0.2 % of its box only, and a random start of the paper's size then
   holds no feasible tread (measured: none in 42 evaluations of the quick
   study).  The sample costs no simulation (g1-g3 only).

References
----------
.. [1] Wheel Profile Optimization of Speed-up Freight Train Based on
   Multi-population Genetic Algorithm, §2.1 (Z1, Z2), §2.3 (g1-g3), §3.
.. [2] EN 14363:2016, running stability tested at 1.1 x the admissible speed.
.. [3] I. M. Sobol', "On the distribution of points in a cube and the
   approximate evaluation of integrals", USSR Comput. Math. Math. Phys. 7
   (1967) 86-112 (the sample of the design box).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from treadopt.errors import ContactError, InfeasibleProfileError
from treadopt.optimize.operators import snap
from treadopt.optimize.problem import (
    ProfileDesignConfig,
    design_conicity,
    design_profile,
    outside_tolerance,
)
from treadopt.profiles import library
from treadopt.stability.conicity_study import ConicityStudyResult, contact_points_3mm

__all__ = ["RULES", "CaseBand", "reachable_designs", "reachable_conicities", "admissible_cones",
           "case_band", "seed_designs", "tolerance_seeds"]

RULES = ("paper", "admissible", "stability-check", "no-tread")
#: Points of the Sobol sample of a case's design box.
SAMPLE_POINTS = 512
#: limits of "no conicity band" (g3 not applied).
NO_BAND = (0.0, 0.999)
#: In-band sample treads checked over the tolerance set per cone (rule 6); a check
#: is one contact table per set-up.
TOLERANCE_CHECKS = 48
#: Tolerance-feasible treads kept per case (the MPGA seeds at most one per population).
TOLERANCE_SEEDS = 8


@dataclass(frozen=True)
class CaseBand:
    """The g3 band of one case and how it was chosen.

    Attributes
    ----------
    case : int
    rule : str, one of :data:`RULES`.
    limits : (lambda_min, lambda_max)
    cone_conicity : float, conicity of the cone whose Z1, Z2 are used.
    z1, z2 : (s, z), m.
    reachable : (min, max) conicity of the constructible treads in the
        sample, or None if none.
    admissible : (min, max) conicity of the admissible run of cones, or None.
    required_speed : float, m/s.
    note : str, the reason in words (summary and report).
    seeds : tuple of design vectors (m), the sample's treads inside the band
        (g1-g3 hold), in sample order: the GA's initial populations start
        from some of them (:func:`seed_designs`).
    tolerance_seeds : tuple of design vectors (m), sample treads inside the
        band at every set-up of the tolerance set (rule 6; empty without one).
    resolution : float or None, m: the GA's design grid the sample lies on.
    """

    case: int
    rule: str
    limits: tuple[float, float]
    cone_conicity: float
    z1: tuple[float, float]
    z2: tuple[float, float]
    reachable: tuple[float, float] | None
    admissible: tuple[float, float] | None
    required_speed: float
    note: str
    seeds: tuple[tuple[float, ...], ...] = ()
    tolerance_seeds: tuple[tuple[float, ...], ...] = ()
    resolution: float | None = None

    def to_json(self) -> dict:
        return {"case": f"case{self.case}", "rule": self.rule, "limits": list(self.limits),
                "cone_conicity": self.cone_conicity,
                "z1_mm": [v * 1e3 for v in self.z1], "z2_mm": [v * 1e3 for v in self.z2],
                "reachable": None if self.reachable is None else list(self.reachable),
                "admissible": None if self.admissible is None else list(self.admissible),
                "required_speed_kmh": self.required_speed * 3.6, "note": self.note,
                "sample_treads_in_band": len(self.seeds),
                "sample_treads_in_band_at_every_setup": len(self.tolerance_seeds)}


def seed_designs(band: CaseBand, k: int, design: ProfileDesignConfig | None = None,
                 max_points: int | None = None) -> np.ndarray:
    """Up to ``k`` sample treads inside the band, spread evenly over the sample order.

    The MPGA's initial populations receive them (one per population first):
    where the feasible set is a small part of the box a random start of the
    paper's size may hold no feasible tread at all - case 2 with the points
    of a high-conicity cone builds a tread in 0.2 % of its box (7 of 4096
    Sobol points, measured), because C must nearly lie on a curve fixed by
    Z1, Z2.  With fewer than ``k`` treads in the band's own sample and a
    ``design`` given, the Sobol sequence is continued up to ``max_points``
    (default 8 x :data:`SAMPLE_POINTS`; its prefix is the band's sample).
    """
    seeds = np.asarray(band.seeds, dtype=float)
    if design is not None and len(seeds) < k:
        n = 8 * SAMPLE_POINTS if max_points is None else int(max_points)
        X, lam = reachable_designs(design, n, band.resolution)
        seeds = X[(lam > band.limits[0]) & (lam < band.limits[1])]
    if seeds.size == 0 or k < 1:
        return np.zeros((0, 0))
    idx = np.unique(np.linspace(0, len(seeds) - 1, min(k, len(seeds))).round().astype(int))
    return seeds[idx]


def reachable_designs(design: ProfileDesignConfig, n: int | None = None,
                      resolution: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Constructible treads of a scrambled Sobol sample of the box, with their conicities.

    ``n`` points (default :data:`SAMPLE_POINTS`); deterministic (generator
    seed 0); designs violating g1/g2 or without a contact solution are left
    out.  With a ``resolution`` [m] the sample points are snapped to the GA's
    design grid (``MPGAConfig.resolution``) first.  Returns ``(X,
    conicity)``: ``(k, n_var)`` design vectors (m) and their equivalent
    conicities at 3 mm.
    """
    from scipy.stats import qmc

    n = SAMPLE_POINTS if n is None else int(n)
    lo, hi = np.asarray(design.lower), np.asarray(design.upper)
    u = qmc.Sobol(lo.size, scramble=True, seed=0).random(n)
    xs, lam = [], []
    # on the GA's design grid (MPGAConfig.resolution): a seed is then the design it becomes
    for x in snap(lo + u * (hi - lo), lo, hi, resolution):
        try:
            lam.append(design_conicity(design_profile(x, design), design))
        except (InfeasibleProfileError, ContactError):
            continue
        xs.append(x)
    return np.asarray(xs, dtype=float).reshape(-1, lo.size), np.asarray(lam, dtype=float)


def reachable_conicities(design: ProfileDesignConfig, n: int | None = None) -> np.ndarray:
    """Conicities of the constructible treads of the Sobol sample (:func:`reachable_designs`)."""
    return reachable_designs(design, n)[1]


def admissible_cones(study: ConicityStudyResult, required_speed: float) -> np.ndarray:
    """Mask of the studied cones whose conservative critical speed >= ``required_speed``."""
    speeds = study.conservative_speeds if study.conservative_speeds is not None \
        else study.critical_speeds
    return np.asarray(speeds, dtype=float) >= required_speed - 1e-9


def _run_around(mask: np.ndarray, k: int) -> tuple[int, int]:
    lo = hi = k
    while lo > 0 and mask[lo - 1]:
        lo -= 1
    while hi < mask.size - 1 and mask[hi + 1]:
        hi += 1
    return lo, hi


def case_band(design: ProfileDesignConfig, study: ConicityStudyResult | None,
              required_speed: float, conicity_band: float, band_rule: str = "auto",
              sample_points: int | None = None, resolution: float | None = None
              ) -> tuple[ProfileDesignConfig, CaseBand]:
    """The design configuration of a case with its g3 band (module docstring).

    Parameters
    ----------
    design : ProfileDesignConfig
        The case's configuration with the best cone's Z1, Z2 and best
        conicity (paper rule).
    study : ConicityStudyResult or None
        The optimal-conicity study (None: the paper's best conicity was
        taken without a study; no admissible set is known).
    required_speed : float, m/s (stability margin x running speed).
    conicity_band : float, half-width of the paper band.
    band_rule : "auto" or "paper".
    sample_points : int, Sobol points of the reachability sample (default
        :data:`SAMPLE_POINTS`).
    resolution : float, m, optional
        The GA's design grid (``MPGAConfig.resolution``): the sample, and so
        the GA's seeds, lie on it.

    Returns
    -------
    (ProfileDesignConfig with ``limits`` set, CaseBand)
    """
    best = design.best_conicity
    paper = (best - conicity_band, best + conicity_band)

    def band(rule, cfg, reach, adm, note, limits=None):
        limits = paper if limits is None else limits
        rng = None if reach is None or reach.size == 0 else (float(reach.min()),
                                                              float(reach.max()))
        out = replace(cfg, limits=None if rule == "paper" else tuple(limits))
        seeds: tuple = ()
        if reach is not None and reach.size:
            inside = (reach > limits[0]) & (reach < limits[1])
            seeds = tuple(tuple(map(float, x)) for x in sample_x[inside])
        return out, CaseBand(design.case, rule, tuple(float(v) for v in limits),
                             float(cfg.best_conicity), cfg.z1, cfg.z2, rng, adm,
                             float(required_speed), note, seeds, resolution=resolution)

    if band_rule == "paper":
        return band("paper", design, None, None, "the paper's band (band_rule = paper)")
    tolerant = bool(design.tolerance_setups)
    interior = study is None or study.has_interior_maximum
    sample_x, reach = reachable_designs(design, sample_points, resolution)
    if interior and reach.size and np.any((reach > paper[0]) & (reach < paper[1])):
        result = band("paper", design, reach, None,
                      "interior optimum and the case reaches best +- band: the paper's rule")
        if not tolerant:
            return result
        robust = _at_every_setup(result)
        if robust is not None:
            return robust
    if study is None:
        if reach.size:
            return band("stability-check", design, reach, None,
                        "no case tread reaches the paper band of the paper's best conicity: "
                        "no conicity band, Des chosen by the direct stability check",
                        NO_BAND)
        return band("no-tread", design, reach, None,
                    "no constructible tread with the paper cone's Z1, Z2")
    ok = admissible_cones(study, required_speed)
    by_speed = [int(k) for k in np.argsort(-study.critical_speeds, kind="stable")
                if k != study.best_index]
    order = [study.best_index] + [k for k in by_speed if ok[k]] + [k for k in by_speed
                                                                   if not ok[k]]
    interior_note = ("the study's optimum is at the edge of the studied range" if not interior
                     else "no tread of the case reaches best +- band")

    def decide(cfg, k_used, reach, which):
        switched = "" if k_used == study.best_index else (
            f"Z1, Z2 from the {'admissible ' if ok[k_used] else ''}cone "
            f"{study.conicities[k_used]:.3f} (the first cone, by critical speed, whose points "
            f"give {which}); ")
        why = interior_note
        if ok[k_used]:
            lo_k, hi_k = _run_around(ok, k_used)
            adm = (float(study.conicities[lo_k]), float(study.conicities[hi_k]))
            if hi_k == lo_k:  # a single admissible cone: the paper's half-width around it
                adm = (adm[0] - conicity_band, adm[1] + conicity_band)
            lim = (max(adm[0], float(reach.min())), min(adm[1], float(reach.max())))
            if lim[0] <= lim[1]:
                # g3 is the admissible span itself: cut to the sampled reach, its edge would
                # fall on a sample tread and exclude it (g3 is strict, paper Eq. 25)
                return band("admissible", cfg, reach, adm,
                            f"{why}: {switched}g3 = conicities of the cones stable to "
                            f"{required_speed * 3.6:.0f} km/h ({adm[0]:.3f}-{adm[1]:.3f}); the "
                            f"case's sampled treads reach {reach.min():.3f}-{reach.max():.3f} "
                            f"(reachable), {lim[0]:.3f}-{lim[1]:.3f} of them inside that band",
                            adm)
            note = (f"{why}: {switched}the case reaches {reach.min():.3f}-{reach.max():.3f}, "
                    f"outside the admissible {adm[0]:.3f}-{adm[1]:.3f}")
        elif not ok.any():
            adm = None
            note = (f"{why}: {switched}no studied cone is stable to "
                    f"{required_speed * 3.6:.0f} km/h")
        else:
            adm = None
            note = (f"{why}: {switched}no admissible cone (stable to "
                    f"{required_speed * 3.6:.0f} km/h) gives constructible treads")
        return band("stability-check", cfg, reach, adm,
                    note + "; no conicity band, Des chosen by the direct stability check",
                    NO_BAND)

    first = None
    which = "treads inside the band at every set-up of the tolerance set"
    for k in order:
        cfg = design
        if k != study.best_index:
            cone = library.conical_tread(float(study.slopes[k]))
            z1, z2 = contact_points_3mm(cone, study.rail, design.geometry, study.amplitude)
            cfg = replace(design, z1=z1, z2=z2, best_conicity=float(study.conicities[k]))
            sample_x, reach = reachable_designs(cfg, sample_points, resolution)
        if not reach.size:
            continue
        plain = decide(cfg, k, reach, "constructible treads")
        if not tolerant or (plain[1].rule == "stability-check" and first is None):
            return plain  # without a band there is nothing to hold at the set-ups
        if plain[1].rule != "stability-check":
            robust = _at_every_setup(decide(cfg, k, reach, which))
            if robust is not None:
                return robust
        if first is None:
            first = plain
    if first is not None:  # rule 6 found no cone: the rule-2 choice, said so
        out, cb = first
        return out, replace(cb, note=cb.note + (
            f"; no studied cone's points give a sample tread inside the band at every set-up "
            f"of the tolerance set (up to {TOLERANCE_CHECKS} in-band treads checked per cone)"))
    return band("no-tread", design, reach, None,
                "no constructible tread with the Z1, Z2 of any studied cone (g1/g2 "
                "everywhere in the sample): nothing to optimise")


def _at_every_setup(result):
    """``result`` (config, CaseBand) with its tolerance seeds, or None if no in-band
    sample tread holds the band at every set-up of the config's tolerance set."""
    cfg, cb = result
    if not cb.seeds:
        return None
    found = tolerance_seeds(np.asarray(cb.seeds), TOLERANCE_SEEDS, cfg,
                            max_checks=TOLERANCE_CHECKS)
    if found.size == 0:
        return None
    return cfg, replace(cb, tolerance_seeds=tuple(tuple(map(float, x)) for x in found),
                        note=cb.note + f"; {len(found)} in-band sample treads (at most "
                        f"{TOLERANCE_SEEDS} sought, {TOLERANCE_CHECKS} checked) stay inside it "
                        "at every set-up of the tolerance set")


def tolerance_seeds(candidates: np.ndarray, k: int, design, max_checks: int = 200
                    ) -> np.ndarray:
    """Up to ``k`` of ``candidates`` (design vectors in the nominal band) whose
    conicity stays in the band at every set-up of ``design.tolerance_setups``:
    the robust GA's feasible starting points.

    The candidates are tried in an order spread evenly over the sample (the
    first, the last, the middle, ...), at most ``max_checks`` of them, so the
    cost stays bounded (a check is one contact table per set-up).
    """
    X = np.asarray(candidates, dtype=float).reshape(-1, 3) if np.size(candidates) else (
        np.zeros((0, 3)))
    if X.shape[0] == 0 or k < 1:
        return np.zeros((0, 0))
    order, seen, step = [], set(), X.shape[0]
    while step >= 1 and len(order) < X.shape[0]:  # a coarse-to-fine sweep of the sample
        new = [i for i in range(0, X.shape[0], step) if i not in seen]
        order += new
        seen.update(new)
        step //= 2
    found = []
    for i in order[:max_checks]:
        try:
            wheel = design_profile(X[i], design)
        except InfeasibleProfileError:
            continue
        if not outside_tolerance(wheel, design):
            found.append(X[i])
            if len(found) == k:
                break
    return np.array(found) if found else np.zeros((0, 0))
