"""The robustness panel of a study's report (docs/robustness.md).

Draws from the ``robustness`` entry of a run's ``summary.json``: per profile
the rules with value, limit and verdict, the conicity at 3 mm over the
set-up tolerance set and the conicity function on the nominal set-up.
"""

from __future__ import annotations

import numpy as np

from treadopt.report.html import Figure, Section, Table, figure_from_matplotlib

__all__ = ["robustness_section", "plot_tolerance_conicity"]


def plot_tolerance_conicity(panel: dict):
    """Conicity at 3 mm per set-up (left) and the conicity function (right), per profile."""
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11.0, 4.0))
    lo, hi = panel["band"]
    for name, entry in panel["profiles"].items():
        g = entry["geometry"]
        c = np.array([np.nan if v is None else v for v in g["conicity_3mm"]], dtype=float)
        ax1.plot(np.arange(c.size), c, "o-", ms=3, lw=0.8, label=name)
        curve = np.array([np.nan if v is None else v for v in g["conicity_curve"]], dtype=float)
        ax2.plot(g["amplitudes_mm"], curve, "o-", ms=3, label=name)
    for ax in (ax1, ax2):
        ax.axhspan(lo, hi, color="0.9", zorder=0, label="admissible band (g3)")
        ax.grid(True, lw=0.3)
    ax1.set_xlabel("set-up (rail x cant x gauge x back-to-back, docs/robustness.md)")
    ax1.set_ylabel("equivalent conicity at 3 mm")
    ax2.set_xlabel("amplitude [mm]")
    ax2.set_ylabel("equivalent conicity (nominal set-up)")
    ax1.legend(fontsize=8)
    fig.tight_layout()
    return fig


def robustness_section(panel: dict | None) -> Section | None:
    """The report section of the panel, or None when the run has none."""
    if not panel or not panel.get("profiles"):
        return None
    names = list(panel["profiles"])
    sec = Section("Robustness panel")
    failed = [n for n in names if not panel["profiles"][n]["passed"]]
    sec.paragraphs.append(
        f"Each profile against the panel's rules, {panel['reference']} as the reference on "
        f"the same seeds ({panel.get('seeds_text', '')}); loaded wagon: "
        f"{panel.get('loaded_wagon', 'k2-loaded')}.  "
        + ("Every profile passes every rule." if not failed else
           "FAILS a rule: " + ", ".join(failed) + "."))
    n_rules = len(panel["profiles"][names[0]]["rules"])
    header = ["rule"] + [f"{n} value" for n in names] + [f"{n} limit / verdict" for n in names]
    rows = []
    for i in range(n_rules):
        rules = [panel["profiles"][n]["rules"][i] for n in names]
        row = [rules[0]["name"]] + [r["value"] for r in rules]
        row += [f"{r['limit']}: {r['verdict'].upper() if r['verdict'] == 'fail' else r['verdict']}"
                for r in rules]
        rows.append(row)
    sec.tables.append(Table([header] + rows, "Robustness rules (docs/robustness.md gives the "
                                             "reasoning and source of each)."))
    life = _wear_life_table(panel, names)
    if life is not None:
        sec.paragraphs.append(life[0])
        sec.tables.append(life[1])
    sec.figures.append(_figure(plot_tolerance_conicity(panel)))
    return sec


def _wear_life_table(panel: dict, names: list[str]) -> tuple[str, Table] | None:
    """The wear-life figures side by side, or None when the panel has no wear evolution."""
    settings = panel.get("wear_life")
    entries = [panel["profiles"][n].get("wear_life") for n in names]
    if settings is None or not any(entries):
        note = next((panel["profiles"][n].get("wear_life_note") for n in names
                     if panel["profiles"][n].get("wear_life_note")), None)
        return None if note is None else (f"Wear life: {note}.", Table(
            [["profile", "wear life"]] + [[n, "n/a"] for n in names], "Wear life: n/a."))
    wall = panel.get("wear_life_s")
    text = (f"Wear life: one wear evolution per profile on the built-in freight duty "
            f"({settings['law']} law, {settings['seeds']} irregularity seed(s), "
            f"{settings['max_depth_step_mm']:g} mm per step) to "
            f"{settings['mileage_km']:.0f} km without stopping at the first re-profiling "
            f"limit; the worn conicity is the median of the states in the last "
            f"{settings['window_km']:.0f} km"
            + ("" if wall is None else f"; {wall:.0f} s for the {len(names)} profiles")
            + " (docs/robustness.md, \"Wear life\").")

    def num(v, spec):
        return "n/a" if v is None else format(v, spec)

    rows = [["figure"] + names]
    fields = (("first re-profiling limit", lambda e: e["life_text"]),
              ("worn conicity at 3 mm", lambda e: e["conicity_text"]),
              ("mileage reached", lambda e: f"{e['reached_km']:.0f} km in {e['steps']} steps"),
              ("Sd / Sh / qR at the end [mm]",
               lambda e: f"{num(e['end_sd_mm'], '.2f')} / {num(e['end_sh_mm'], '.2f')} / "
                         f"{num(e['end_qr_mm'], '.2f')}"),
              ("stopped early", lambda e: e["stopped"] or "no"))
    for label, fn in fields:
        rows.append([label] + [("n/a: " + (panel["profiles"][n].get("wear_life_note") or ""))
                               if e is None else fn(e) for n, e in zip(names, entries,
                                                                       strict=True)])
    return text, Table(rows, "Wear life of each profile (the verdicts are the wear_life and "
                             "worn_conicity rules above).")


def _figure(fig) -> Figure:
    return figure_from_matplotlib(fig, "Equivalent conicity at 3 mm over the set-up tolerance "
                                       "set and the conicity function on the nominal set-up.",
                                  "robustness")


def unseen_section(unseen: dict | None) -> Section | None:
    """Design - LM on the unseen seeds, per condition (paired mean, 95 % interval)."""
    if not unseen or not unseen.get("designs"):
        return None
    sec = Section("Judged on unseen seeds")
    sec.paragraphs.append(
        f"Paired differences of f, design - {unseen['reference']}, on "
        f"{len(unseen['seeds'])} irregularity seeds that neither the GA nor the selection "
        f"used ({unseen['seeds'][0]}-{unseen['seeds'][-1]}); negative is better.  The "
        "interval is the 95 % Student-t interval of the mean difference.")
    rows = [["condition"] + [f"{n}: mean (95 % CI), better on" for n in unseen["designs"]]]
    for label in unseen["conditions"]:
        row = [label]
        for rows_of in unseen["designs"].values():
            r = rows_of.get(label, {})
            if r.get("status") != "ok":
                row.append(f"not compared ({r.get('status', 'missing')})")
                continue
            lo, hi = r["ci"]
            row.append(f"{r['mean']:+.4f} ({lo:+.4f} to {hi:+.4f}; {100 * r['relative']:+.1f} %)"
                       f", {100 * r['share_better']:.0f} % of seeds")
        rows.append(row)
    sec.tables.append(Table(rows, "Design - LM on unseen seeds and set-ups."))
    return sec
