"""A small campaign from Python: scenario B on a 2 × 2 grid of morphologies (heights 1.60
and 1.85 m, BMIs 20 and 28), a few MTME evaluations, and the suitability map drawn with
matplotlib.

    python examples/small_campaign.py OUT_DIR [--evaluations 12] [--seed 1]

Writes OUT_DIR/suitability_map.png, fail_rate.png, parameter_maps.png (matplotlib) and
the run directory OUT_DIR/run (archive.json, archive.csv, log.csv and the figures of
``wsm campaign``). About 2 s per evaluation on two cores.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no window

import matplotlib.pyplot as plt  # noqa: E402

import wsm  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", type=Path, help="output directory")
    ap.add_argument("--evaluations", type=int, default=12)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=None)
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    scenario = wsm.Scenario.from_toml(ROOT / "assets" / "scenario_b.toml")
    scenario = scenario.with_population(heights=(1.60, 1.85, 2), bmis=(20.0, 28.0, 2))
    print(f"{scenario.name}: {scenario.n_tasks} morphologies, "
          f"{len(scenario.parameter_names)} parameters")

    campaign = wsm.run_campaign(scenario, "mtme", args.evaluations, args.seed,
                                threads=args.threads, progress=False)
    a = campaign.archive
    print(f"{campaign.algorithm}: {campaign.evaluations} evaluations in "
          f"{campaign.wall_time:.1f} s, fail rate {100 * campaign.fail_rate():.0f} %")
    for k in range(len(a)):
        why = f" ({a.termination[k]})" if a.termination[k] else ""
        print(f"  height {a.height[k]:.2f} m, BMI {a.bmi[k]:4.1f}: {a.status[k]}{why}, "
              f"f_suit {a.f_suit[k]:.4g}, eps_p {1e3 * a.eps_p[k]:.1f} mm")

    fig, ax = plt.subplots(figsize=(8, 6), constrained_layout=True)
    wsm.plot.suitability_map(campaign, ax=ax)
    fig.savefig(args.out / "suitability_map.png", dpi=100)
    wsm.plot.fail_rate(campaign).figure.savefig(args.out / "fail_rate.png", dpi=100)
    wsm.plot.parameter_maps(campaign).savefig(args.out / "parameter_maps.png", dpi=80)
    plt.close("all")
    files = campaign.save(args.out / "run")
    print(f"figures in {args.out}, run directory {args.out / 'run'} ({len(files)} files)")


if __name__ == "__main__":
    main()
