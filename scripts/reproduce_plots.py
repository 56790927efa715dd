"""Figures for scripts/reproduce_paper.py, like P1's Figs 9-11 (matplotlib, Agg backend).

arm_poses.png   the planar arm over the run (every 20th iteration), tool fixed at x_d;
stiffness.png   K_x entries [N/mm] and the objective u vs iteration, crossing/steady marked;
ellipses.png    stiffness ellipses at q_in, the k_x12 crossing and the halt, with K_xd.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from nullspace_stiffness_controller.core import p1  # noqa: E402
from nullspace_stiffness_controller.core import stiffness as st  # noqa: E402

N_MM = 1e-3


def _arm_points(q) -> np.ndarray:
    l1, l2, l3 = p1.L_P1
    a = np.cumsum(q)
    pts = [np.zeros(2)]
    for length, ang in zip((l1, l2, l3), a):
        pts.append(pts[-1] + length * np.array([np.cos(ang), np.sin(ang)]))
    return np.array(pts)


def plot_poses(r: dict, path: Path) -> Path:
    qs = r["trace"]["q"]
    fig, ax = plt.subplots(figsize=(6, 5))
    idx = list(range(0, len(qs), 20)) + ([len(qs) - 1] if (len(qs) - 1) % 20 else [])
    cmap = plt.get_cmap("viridis")
    for i in idx:
        pts = _arm_points(qs[i])
        ax.plot(pts[:, 0], pts[:, 1], "-o", color=cmap(i / max(len(qs) - 1, 1)), ms=3, lw=1.5,
                label=f"it {i}" if i in (idx[0], idx[len(idx) // 2], idx[-1]) else None)
    x_d = r["trace"]["x_d"]
    ax.plot(*x_d, "r*", ms=12, label="x_d")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"CASE#{r['case']} self-motion ({r['objective']}), drift {r['max_tcp_drift_m']:.1e} m")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_stiffness(runs: dict, path: Path) -> Path:
    fig, axes = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    for name, r in runs.items():
        K = r["trace"]["K_x"] * N_MM
        it = np.arange(len(K))
        style = "-" if name == "offdiag" else "--"
        for (i, j), lab in (((0, 0), "k11"), ((0, 1), "k12"), ((1, 1), "k22")):
            axes[0].plot(it, K[:, i, j], style, label=f"{lab} ({name})")
        u = np.asarray(r["objective_per_iteration"])
        axes[1].plot(it, u / u[0], style, label=f"u/u_in ({name})")
        for key, mark in (("offdiag_zero_crossing_iteration", ":"), ("steady_iteration", "-.")):
            if r[key] is not None and name == "offdiag":
                for ax in axes:
                    ax.axvline(r[key], ls=mark, color="gray", lw=0.8)
    axes[0].axhline(0, color="k", lw=0.5)
    axes[0].set_ylabel(f"K_x entries [N/mm] ({next(iter(runs.values()))['model']} model)")
    axes[0].legend(fontsize=7, ncol=2)
    axes[1].set_ylabel("objective, normalised")
    axes[1].set_xlabel("iteration")
    axes[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _ellipse_points(K: np.ndarray) -> np.ndarray:
    vals, vecs, _ = st.ellipse(K)
    t = np.linspace(0, 2 * np.pi, 200)
    return (vecs @ np.diag(vals) @ np.stack([np.cos(t), np.sin(t)])).T


def plot_ellipses(r: dict, path: Path) -> Path:
    K = r["trace"]["K_x"]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    marks = {"q_in": 0, "halt": len(K) - 1}
    if r["offdiag_zero_crossing_iteration"] is not None:
        marks["crossing"] = r["offdiag_zero_crossing_iteration"]
    for name, i in marks.items():
        pts = _ellipse_points(K[i]) * N_MM
        ax.plot(pts[:, 0], pts[:, 1], label=f"{name} (it {i})")
    pts = _ellipse_points(r["trace"]["K_xd"]) * N_MM
    ax.plot(pts[:, 0], pts[:, 1], "k--", label="K_xd")
    ax.set_aspect("equal")
    ax.set_xlabel("[N/mm]")
    ax.set_ylabel("[N/mm]")
    ax.set_title(f"stiffness ellipses, CASE#{r['case']} ({r['model']} model, {r['objective']})")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def write_plots(r: dict, runs: dict, out_dir: Path) -> list[Path]:
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    return [plot_poses(r, out_dir / "arm_poses.png"), plot_stiffness(runs, out_dir / "stiffness.png"),
            plot_ellipses(r, out_dir / "ellipses.png")]
