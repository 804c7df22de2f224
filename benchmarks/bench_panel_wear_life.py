"""The robustness panel's wear life of built-in treads or profile files (docs/robustness.md,
"Wear life").

Runs :func:`treadopt.study.robustness.wear_lives` (one wear evolution per
profile, the panel's settings unless changed) and prints per profile the
first re-profiling limit, the worn conicity (median, range, states), the end
measures and the wall time.

    python benchmarks/bench_panel_wear_life.py [--depth-mm 0.5] [--seeds 1]
        [--law usfd] [--workers 1] [WHEEL ...]
"""

from __future__ import annotations

import argparse
import time

from treadopt.study.config import resolve_profile
from treadopt.study.robustness import wear_lives
from treadopt.study.wear_life import PanelWearSettings


def main() -> None:
    d = PanelWearSettings()
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("wheels", nargs="*", default=["LM"])
    ap.add_argument("--depth-mm", type=float, default=d.max_depth_step_mm)
    ap.add_argument("--seeds", type=int, default=d.seeds)
    ap.add_argument("--law", default=d.law)
    ap.add_argument("--mileage-km", type=float, default=d.mileage_km)
    ap.add_argument("--window-km", type=float, default=d.window_km)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--rail", default="CN60")
    args = ap.parse_args()
    settings = PanelWearSettings(law=args.law, mileage_km=args.mileage_km,
                                 window_km=args.window_km, max_depth_step_mm=args.depth_mm,
                                 seeds=args.seeds)
    print(f"settings: {settings.to_dict()}, workers {args.workers}")
    for name in args.wheels:
        t0 = time.perf_counter()
        (fig, note), = wear_lives([(name, resolve_profile(name, "wheel"), args.rail)], settings,
                                  args.workers)
        wall = time.perf_counter() - t0
        if fig is None:
            print(f"{name}: {note} ({wall:.0f} s)")
            continue
        print(f"{name}: {wall:.0f} s, {fig.steps} steps to {fig.reached_km:.0f} km"
              + (f" (stopped: {fig.stopped})" if fig.stopped else ""))
        print(f"   first limit: {fig.life_text()}")
        print(f"   conicity at 3 mm at {fig.target_km:.0f} km: {fig.conicity_text()}")
        print(f"   end: Sd {fig.end_sd_mm:.2f} Sh {fig.end_sh_mm:.2f} qR {fig.end_qr_mm:.2f} mm"
              if None not in (fig.end_sd_mm, fig.end_sh_mm, fig.end_qr_mm) else
              f"   end: Sd {fig.end_sd_mm} Sh {fig.end_sh_mm} qR {fig.end_qr_mm} mm")


if __name__ == "__main__":
    main()
