"""summary.md and the plots of a finished cohort (written next to patients.parquet)."""

from __future__ import annotations

import math
from pathlib import Path

import pyarrow as pa

PLOTS = (
    "gains_vs_beta.png",
    "final_time_hist.png",
    "final_time_vs_weakness.png",
    "orthosis_share_vs_weakness.png",
)
GRADE_COLOURS = {"B": "tab:red", "C": "tab:orange", "D": "tab:green"}


def _quantiles(values):
    v = sorted(x for x in values if x is not None and math.isfinite(x))
    if not v:
        return None

    def q(p):
        k = (len(v) - 1) * p
        lo, hi = math.floor(k), math.ceil(k)
        return v[lo] + (v[hi] - v[lo]) * (k - lo)

    return len(v), q(0.05), q(0.25), q(0.5), q(0.75), q(0.95)


def summary_markdown(table: pa.Table, stats=None) -> str:
    rows = table.to_pylist()
    ok = [r for r in rows if r["status"] == "ok"]
    errors = [r for r in rows if r["status"] != "ok"]
    seed = rows[0]["seed"] if rows else None
    lines = [
        "# Virtual SCI cohort",
        "",
        f"{len(rows)} patients, seed {seed} (cohort model: docs/population.md); "
        f"{len(ok)} complete, {len(errors)} with an error.",
        "",
    ]
    if stats is not None:
        lines += [
            f"This run: {stats.computed} patients computed, {stats.skipped} taken from earlier runs, "
            f"{stats.wall_time_s:.1f} s wall time on {stats.mode} ({stats.workers} workers): "
            f"{stats.patients_per_minute:.1f} patients/min.",
            "",
        ]
    sims = sum(r["simulations"] for r in rows)
    wall = sum(r["wall_time_s"] for r in rows)
    cpu = sum(r["cpu_time_s"] for r in rows)
    lines += [f"FMU simulations: {sims}; summed over patients: task wall time {wall:.1f} s, "
              f"kafo CPU time {cpu:.1f} s.", ""]
    grades = sorted({r["ais_grade"] for r in rows})
    lines += ["| AIS grade | patients | errors |", "|---|---|---|"]
    for g in grades:
        lines.append(
            f"| {g} | {sum(r['ais_grade'] == g for r in rows)} | "
            f"{sum(r['ais_grade'] == g and r['status'] != 'ok' for r in rows)} |"
        )
    lines += [
        "",
        "Spread over the complete patients (5 %, 25 %, median, 75 %, 95 %):",
        "",
        "| quantity | grade | n | 5 % | 25 % | median | 75 % | 95 % |",
        "|---|---|---|---|---|---|---|---|",
    ]
    quantities = (
        ("k_p [V/rad]", "kp"),
        ("k_i [V/(rad·s)]", "ki"),
        ("J", "cost"),
        ("MISE [rad²] at 0.987 s", "mise"),
        ("final time [s]", "final_time"),
        ("orthosis share of knee torque", "orthosis_share"),
        ("peak muscle power [W]", "peak_muscle_power"),
        ("β", "beta"),
        ("body mass [kg]", "body_mass"),
    )
    for label, col in quantities:
        for g in ["all", *grades]:
            sel = [r[col] for r in ok if g == "all" or r["ais_grade"] == g]
            q = _quantiles(sel)
            if q is None:
                continue
            n, *qs = q
            lines.append(f"| {label} | {g} | {n} | " + " | ".join(f"{x:.4g}" for x in qs) + " |")
    presets = [r for r in rows if r["preset"]]
    if presets:
        lines += [
            "",
            "The paper's patients (fixed members 0–2):",
            "",
            "| patient | β | k_p | k_i | J | final time [s] | orthosis share |",
            "|---|---|---|---|---|---|---|",
        ]
        for r in presets:
            f = lambda x, fmt: "—" if x is None else format(x, fmt)  # noqa: E731
            lines.append(
                f"| {r['preset']} | {r['beta']} | {f(r['kp'], '.4g')} | {f(r['ki'], '.4g')} | "
                f"{f(r['cost'], '.4g')} | {f(r['final_time'], '.4g')} | {f(r['orthosis_share'], '.3f')} |"
            )
    if errors:
        lines += ["", f"Errors ({len(errors)}; first 20):", ""]
        for r in errors[:20]:
            lines.append(f"- patient {r['index']} ({r['ais_grade']}, β {r['beta']}): {r['error_stage']}: {r['error']}")
    lines += ["", "Plots: " + ", ".join(f"[{p}](plots/{p})" for p in PLOTS), ""]
    return "\n".join(lines)


def write_plots(table: pa.Table, dir: Path) -> list:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    dir.mkdir(parents=True, exist_ok=True)
    ok = [r for r in table.to_pylist() if r["status"] == "ok"]
    by_grade = {}
    for r in ok:
        by_grade.setdefault(r["ais_grade"], []).append(r)

    def scatter(ax, x, y, xlabel, ylabel):
        for g, rs in sorted(by_grade.items()):
            ax.scatter([r[x] for r in rs], [r[y] for r in rs], s=12, alpha=0.7,
                       color=GRADE_COLOURS.get(g), label=f"AIS {g}")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        if by_grade:
            ax.legend()

    paths = []
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    scatter(axes[0], "beta", "kp", "β", "tuned k_p [V/rad]")
    axes[0].set_yscale("log")
    scatter(axes[1], "beta", "ki", "β", "tuned k_i [V/(rad·s)]")
    axes[1].set_yscale("symlog", linthresh=1.0)
    fig.suptitle("Tuned PI gains against β")
    paths.append(_save(fig, dir / PLOTS[0], plt))

    fig, ax = plt.subplots(figsize=(6, 4))
    ft = [r["final_time"] for r in ok]
    if ft:
        ax.hist(ft, bins=min(40, max(5, len(ft) // 5)), color="tab:blue", alpha=0.8)
    ax.set_xlabel("final time [s] (MISE < threshold)")
    ax.set_ylabel("patients")
    ax.grid(alpha=0.3)
    paths.append(_save(fig, dir / PLOTS[1], plt))

    fig, ax = plt.subplots(figsize=(6, 4))
    scatter(ax, "mean_weakness", "final_time", "mean weakness factor p̄ (1 = healthy)", "final time [s]")
    paths.append(_save(fig, dir / PLOTS[2], plt))

    fig, ax = plt.subplots(figsize=(6, 4))
    scatter(ax, "mean_weakness", "orthosis_share", "mean weakness factor p̄ (1 = healthy)",
            "orthosis share of the knee torque")
    paths.append(_save(fig, dir / PLOTS[3], plt))
    return paths


def _save(fig, path: Path, plt) -> Path:
    fig.tight_layout()
    tmp = path.with_name("." + path.name)
    fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
    tmp.replace(path)
    return path


def write_report(table: pa.Table, out: Path, stats=None) -> list:
    out = Path(out)
    plots = write_plots(table, out / "plots")
    summary = out / "summary.md"
    tmp = summary.with_name(".summary.md.tmp")
    tmp.write_text(summary_markdown(table, stats))
    tmp.replace(summary)
    return [summary, *plots]
