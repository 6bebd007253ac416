"""Matplotlib figures of campaigns and evaluations, for notebooks: the suitability map,
fail-rate curves, parameter maps and the time series of one evaluation.

The same figures as the PNGs of ``wsm campaign`` (drawn there by the Rust crate), with
the same colour conventions: on the height × BMI grid, M_p− cells that completed the
activity (``inaccurate``) are red by f_perf, ``terminated`` cells dark red and hatched,
M_p+ cells (``suitable``) green by f_ergo (light = low effort), not-evaluated cells grey;
contour lines join percentiles of f_ergo over M_p+.

matplotlib is imported when a function is called (``import wsm`` does not need it). Every
function draws into the given ``ax``/``fig`` or a new figure and returns it.
"""

from __future__ import annotations

from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import _native
from ._native import Archive, Campaign, EvaluationResult

__all__ = ["suitability_map", "fail_rate", "parameter_maps", "time_series"]

_RGB = Tuple[float, float, float]

# Fixed colours of the map cells. The Rust figures' own (crates/wsm-core/src/outputs/
# color.rs) are crate-private there; the colour *scales* come from the extension.
_TERMINATED: _RGB = (95 / 255, 12 / 255, 12 / 255)
_TERMINATED_HATCH: _RGB = (150 / 255, 45 / 255, 45 / 255)
_TERMINATED_MARK: _RGB = (240 / 255, 140 / 255, 140 / 255)
_NOT_EVALUATED: _RGB = (175 / 255, 175 / 255, 175 / 255)
_CONTOUR: _RGB = (20 / 255, 20 / 255, 70 / 255)


def _cmap(name: str) -> Any:
    """The Rust figures' colour scale ``name`` (green, red, viridis) as a colormap."""
    from matplotlib.colors import ListedColormap

    return ListedColormap(_native.colour_scale(name, 256) / 255.0, name=f"wsm_{name}")


def _colour(name: str, t: float) -> _RGB:
    """The colour at ``t`` in [0, 1] of the scale ``name``."""
    c = _native.colour_scale(name, 101)[int(round(100 * t))] / 255.0
    return (float(c[0]), float(c[1]), float(c[2]))


def _new_axes(ax: Any, figsize: Tuple[float, float]) -> Any:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots(figsize=figsize, constrained_layout=True)
    return ax


def _archive(x: Union[Campaign, Archive]) -> Archive:
    if isinstance(x, Campaign):
        return x.archive
    if isinstance(x, Archive):
        return x
    raise ValueError(f"expected a wsm.Campaign or a wsm.Archive, got {type(x).__name__}")


def _norm(values: npt.NDArray[np.float64]) -> Any:
    """A Normalize over the finite ``values`` (a unit range when there are none)."""
    from matplotlib.colors import Normalize

    v = values[np.isfinite(values)]
    if v.size == 0:
        return Normalize(0.0, 1.0)
    lo, hi = float(v.min()), float(v.max())
    if hi <= lo:
        hi = lo + max(abs(lo) * 1e-3, 1e-9)
    return Normalize(lo, hi)


def _grid_axes(ax: Any, a: Archive) -> None:
    """BMI columns left to right, height rows bottom to top; ticks at cell centres."""
    nh, nb = len(a.heights), len(a.bmis)

    def every(n: int) -> int:
        return max(1, -(-n // 15))

    ax.set_xticks(range(0, nb, every(nb)))
    ax.set_xticklabels([f"{b:g}" for b in a.bmis[:: every(nb)]])
    ax.set_yticks(range(0, nh, every(nh)))
    ax.set_yticklabels([f"{h:.2f}" for h in a.heights[:: every(nh)]])
    ax.set_xlim(-0.5, nb - 0.5)
    ax.set_ylim(-0.5, nh - 0.5)
    ax.set_xlabel("BMI [kg/m²]")
    ax.set_ylabel("height [m]")
    ax.set_aspect("auto")


def suitability_map(
    campaign: Union[Campaign, Archive],
    ax: Any = None,
    contours: bool = True,
    percentiles: Sequence[float] = (20, 40, 60, 80),
    colorbars: bool = True,
    title: Optional[str] = None,
) -> Any:
    """Draws the suitability map of a campaign (or of its archive) on ``ax`` (a new
    figure when None) and returns the axes.

    Cells: M_p+ green by f_ergo, inaccurate M_p− red by f_perf, terminated dark red
    (hatched, ×), not evaluated grey. With ``contours``, lines at the ``percentiles`` of
    f_ergo over M_p+ (when at least two cells are suitable and the grid is at least 2 × 2).
    """
    import matplotlib.patches as mpatches

    a = _archive(campaign)
    ax = _new_axes(ax, (8.0, 6.0))
    nh, nb = len(a.heights), len(a.bmis)
    status = a.grid("status")
    ergo = np.where(status == "suitable", a.grid("f_ergo"), np.nan)
    perf = np.where(status == "inaccurate", a.grid("f_perf"), np.nan)
    greens, reds = _cmap("green"), _cmap("red")
    ergo_norm, perf_norm = _norm(ergo), _norm(perf)
    x = np.arange(nb + 1) - 0.5
    y = np.arange(nh + 1) - 0.5
    base = np.full((nh, nb, 3), _NOT_EVALUATED)
    base[status == "terminated"] = _TERMINATED
    ax.pcolormesh(x, y, base, shading="flat")
    m_ergo = ax.pcolormesh(x, y, np.ma.masked_invalid(ergo), cmap=greens, norm=ergo_norm,
                           shading="flat", edgecolors="white", linewidth=0.5)
    m_perf = ax.pcolormesh(x, y, np.ma.masked_invalid(perf), cmap=reds, norm=perf_norm,
                           shading="flat", edgecolors="white", linewidth=0.5)
    for i, j in zip(*np.nonzero(status == "terminated")):
        ax.add_patch(mpatches.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, hatch="///",
                                        edgecolor=_TERMINATED_HATCH, linewidth=0))
        ax.plot([j], [i], marker="x", color=_TERMINATED_MARK, markersize=8, mew=2)
    levels: List[float] = []
    suitable = ergo[np.isfinite(ergo)]
    if contours and suitable.size >= 2 and nh >= 2 and nb >= 2:
        for p in percentiles:
            v = float(np.percentile(suitable, p))
            if not levels or v > levels[-1]:
                levels.append(v)
        if levels:
            cs = ax.contour(np.arange(nb), np.arange(nh), np.ma.masked_invalid(ergo),
                            levels=levels, colors=[_CONTOUR], linewidths=1.5)
            labels = {lv: f"p{p:g}" for lv, p in zip(levels, percentiles)}
            ax.clabel(cs, fmt=lambda v: labels.get(v, f"{v:.3g}"), fontsize=8)
    _grid_axes(ax, a)
    n = len(a)
    fail = int(np.count_nonzero(status != "suitable"))
    name = title
    if name is None and isinstance(campaign, Campaign):
        name = f"{campaign.scenario_name} · {campaign.algorithm}"
    head = f"{name}\n" if name else ""
    ax.set_title(f"{head}{fail}/{n} morphologies without a suitable behaviour "
                 f"(fail rate {100.0 * fail / max(n, 1):.0f} %)", fontsize=10)
    if colorbars:
        fig = ax.figure
        cb = fig.colorbar(m_ergo, ax=ax, fraction=0.05, pad=0.02)
        cb.set_label("f_ergo (M_p+)")
        for lv in levels:
            cb.ax.axhline(lv, color=_CONTOUR, linewidth=1.5)
        cb2 = fig.colorbar(m_perf, ax=ax, fraction=0.05, pad=0.08)
        cb2.set_label("f_perf (M_p−, inaccurate)")
    handles = [
        mpatches.Patch(color=_colour("green", 0.5), label="suitable (M_p+)"),
        mpatches.Patch(color=_colour("red", 0.5), label="inaccurate (M_p−)"),
        mpatches.Patch(facecolor=_TERMINATED, hatch="///",
                       edgecolor=_TERMINATED_HATCH, label="terminated"),
        mpatches.Patch(color=_NOT_EVALUATED, label="not evaluated"),
    ]
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=4,
              fontsize=8, frameon=False)
    return ax


def _curves(runs: Any) -> Dict[str, List[Tuple[np.ndarray, np.ndarray]]]:
    """``{label: [(evaluations, fail_rate), ...]}`` of a campaign, a list of campaigns
    (one label per algorithm) or a dict ``label → campaign(s)``."""
    def curve(c: Any) -> Tuple[np.ndarray, np.ndarray]:
        if not isinstance(c, Campaign):
            raise ValueError(f"expected a wsm.Campaign, got {type(c).__name__}")
        k = c.curve
        return np.asarray(k["evaluations"], dtype=float), np.asarray(k["fail_rate"])

    out: Dict[str, List[Tuple[np.ndarray, np.ndarray]]] = {}
    if isinstance(runs, Campaign):
        out[runs.algorithm] = [curve(runs)]
    elif isinstance(runs, Mapping):
        for label, v in runs.items():
            vs = v if isinstance(v, (list, tuple)) else [v]
            out[str(label)] = [curve(c) for c in vs]
    else:
        for c in runs:
            out.setdefault(c.algorithm if isinstance(c, Campaign) else "?", []).append(curve(c))
    return out


def fail_rate(runs: Any, ax: Any = None, log_x: bool = False) -> Any:
    """Fail rate (fraction of morphologies without a suitable behaviour) against the
    number of evaluations, from the campaigns' progress curves. ``runs``: a campaign, a
    list of campaigns (grouped by algorithm) or a dict ``label → campaign or list of
    campaigns`` (several seeds: their mean, with the min–max band)."""
    ax = _new_axes(ax, (7.0, 4.5))
    for label, curves in _curves(runs).items():
        if len(curves) == 1:
            ev, fr = curves[0]
            ax.step(ev, 100.0 * fr, where="post", label=label)
            continue
        grid = np.unique(np.concatenate([ev for ev, _ in curves]))
        rates = []
        for ev, fr in curves:
            idx = np.searchsorted(ev, grid, side="right") - 1
            rates.append(np.where(idx >= 0, fr[np.clip(idx, 0, None)], 1.0))
        r = 100.0 * np.array(rates)
        (line,) = ax.step(grid, r.mean(axis=0), where="post", label=f"{label} (n={len(curves)})")
        ax.fill_between(grid, r.min(axis=0), r.max(axis=0), step="post", alpha=0.2,
                        color=line.get_color())
    if log_x:
        ax.set_xscale("log")
    ax.set_xlabel("evaluations")
    ax.set_ylabel("fail rate [%]")
    ax.set_ylim(-2, 102)
    ax.grid(True, alpha=0.3)
    ax.legend()
    return ax


_UNITS = {
    "posture_gain": "1/s²",
    "hand_gain": "1/s²",
    "feet_dx": "m",
    "feet_dy": "m",
    "feet_x_root": "m",
    "feet_y_root": "m",
}


def parameter_maps(campaign: Union[Campaign, Archive], fig: Any = None,
                   suitable_only: bool = False) -> Any:
    """One map per optimised parameter: the elite's value (physical units) on the
    height × BMI grid, viridis, not-evaluated cells grey (with ``suitable_only``, also
    the cells outside M_p+). Returns the figure (2 × 5 panels)."""
    a = _archive(campaign)
    if fig is None:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=(18.0, 7.0), constrained_layout=True)
    names = a.parameter_names
    ncols = 5
    nrows = -(-len(names) // ncols)
    axes = fig.subplots(nrows, ncols, squeeze=False)

    cmap = _cmap("viridis").with_extremes(bad=_NOT_EVALUATED)
    status = a.grid("status")
    hide = status == "not_evaluated"
    if suitable_only:
        hide |= status != "suitable"
    nh, nb = len(a.heights), len(a.bmis)
    x, y = np.arange(nb + 1) - 0.5, np.arange(nh + 1) - 0.5
    for k, ax in enumerate(axes.flat):
        if k >= len(names):
            ax.set_visible(False)
            continue
        v = np.where(hide, np.nan, a.grid(a.parameters[:, k]))
        m = ax.pcolormesh(x, y, np.ma.masked_invalid(v), cmap=cmap, shading="flat")
        _grid_axes(ax, a)
        unit = _UNITS.get(names[k])
        ax.set_title(names[k] + (f" [{unit}]" if unit else ""), fontsize=10)
        fig.colorbar(m, ax=ax)
    if isinstance(campaign, Campaign):
        fig.suptitle(f"Optimised parameters — {campaign.scenario_name} · {campaign.algorithm}")
    return fig


def time_series(result: EvaluationResult, fig: Any = None) -> Any:
    """The time series of one evaluation (``wsm.evaluate(..., series=True)``): hand/tool
    tracking error [mm], back flexion [deg], CoM margin [m], normalised lumbar torques
    and the per-joint effort max |τ|/τ_max. Returns the figure."""
    if result.t is None:
        raise ValueError("this result has no time series (evaluate with series=True)")
    if fig is None:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=(10.0, 9.0), constrained_layout=True)
    axes = fig.subplots(4, 1, sharex=True)
    t = result.t
    assert result.tracking_error is not None and result.lumbar is not None
    assert result.joint_effort is not None and result.back_flexion is not None
    axes[0].plot(t, 1e3 * result.tracking_error)
    axes[0].set_ylabel("tracking error [mm]")
    axes[1].plot(t, result.back_flexion, label="back flexion [deg]")
    axes[1].set_ylabel("back flexion [deg]")
    ax2 = axes[1].twinx()
    ax2.plot(t, result.com_margin, color="tab:orange")
    ax2.set_ylabel("CoM margin [m]", color="tab:orange")
    for k, name in enumerate(("flexion", "lateral bending", "axial rotation")):
        axes[2].plot(t, result.lumbar[:, k], label=name)
    axes[2].set_ylabel("L5/S1 τ/τ_max")
    axes[2].legend(fontsize=8)
    effort = np.abs(result.joint_effort)
    im = axes[3].imshow(effort.T, aspect="auto", origin="lower", cmap="viridis",
                        extent=(t[0], t[-1] if len(t) > 1 else t[0] + 1, -0.5,
                                effort.shape[1] - 0.5))
    axes[3].set_yticks(range(len(result.joint_names or [])))
    axes[3].set_yticklabels(result.joint_names or [], fontsize=6)
    axes[3].set_xlabel("t [s]")
    fig.colorbar(im, ax=axes[3], label="max |τ|/τ_max")
    fig.suptitle(f"{result.status}: f_suit {result.f_suit:.4g}, ε_p {1e3 * result.eps_p:.1f} mm, "
                 f"ε_r {result.eps_r:.1f}°")
    return fig
