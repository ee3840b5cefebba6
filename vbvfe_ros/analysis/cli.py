"""vbvfe-analyze: how far the recorded model was from a fine conventional ANCF reference.

    vbvfe-analyze RECORDING.mcap [--out DIR] [--reference-elements N] [--reference-dt DT]
                  [--reference-tolerance PCT] [--reference-levels K]
                  [--reference-integrator rk4|generalized-alpha|other]
                  [--save-reference REF.mcap] [--reference-recording REF.mcap]
                  [--no-reference]
    vbvfe-analyze sweep [--alphas A ...] [--times T ...] [--axial FORM] [--vfe ale|paper]
                        [--elements N] [--workers N] [--scheduler tcp://HOST:8786]

Writes DIR/summary.json, PNG plots and DIR/report.md (DIR defaults to RECORDING's name with
`_analysis`).  With a winch the length out L(t) and the node count change along the
recording: each sample is read with its own, and the reference is refined until it stops
moving (docs/accuracy.md)."""
import argparse
import json
import os
import sys
import warnings

import numpy as np

from ..embedding import AXIS_NAMES, OUT_OF_PLANE, out_of_plane, vertical
from .compare import analyse_recording


def _progress(i, n):
    if i == n or i % max(1, n // 50) == 0:
        bar = "#" * int(40 * i / n)
        print(f"\rre-simulating the reference [{bar:<40s}] {i}/{n}", end="", file=sys.stderr,
              flush=True)
        if i == n:
            print(file=sys.stderr)


def _save(fig, out, name, files, what):
    """Write the figure to out/name and note in files what it shows."""
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=110)
    files[name] = what
    import matplotlib.pyplot as plt
    plt.close(fig)


def _pilot_plots(result, out, files):
    """Snapshots, top force, tension along the line, wetted length and σ*: what the
    recording itself says, without the reference."""
    import matplotlib
    import matplotlib.pyplot as plt
    t, pilot, summary = result["t"], result["pilot"], result["summary"]
    scenario = result["scenario"]
    nodes, n_nodes = result["nodes_3d"], result["n_nodes"]
    length = result["length_out"]

    spatial = bool(np.any(out_of_plane(nodes) != 0.0))       # y recorded: a top view too
    fig, axes = plt.subplots(1, 2 if spatial else 1, figsize=(11 if spatial else 6, 5),
                             squeeze=False)
    picks = np.unique(np.linspace(0, len(t) - 1, min(11, len(t))).astype(int))
    cmap = plt.get_cmap("viridis")
    norm = matplotlib.colors.Normalize(t[0], t[-1] if t[-1] > t[0] else t[0] + 1.0)
    views = [(axes[0, 0], 2, "z")] + ([(axes[0, 1], 1, "y")] if spatial else [])
    for ax, c, name in views:
        for i in picks:
            own = nodes[i, :n_nodes[i]]                # the sample's own nodes
            ax.plot(own[:, 0], own[:, c], color=cmap(norm(t[i])), lw=1.2)
            ax.plot(own[-1, 0], own[-1, c], "o", ms=3, color=cmap(norm(t[i])))
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x (m)")
        ax.set_ylabel(f"{name} (m)")
    ax = axes[0, 0]
    if scenario.water is not None:
        ax.axhline(scenario.water.level_at(t[-1]), color="C0", ls=":", label="water line")
        ax.legend(loc="best")
    fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap), ax=axes[0, -1],
                 label="t (s)")
    ax.set_title(f"the line at {len(picks)} instants (dot: the bottom end)")
    if spatial:
        axes[0, 1].set_title("seen from above")
    _save(fig, out, "snapshots.png", files,
          "the line in the x–z plane at evenly spaced times (colour: t), the water line dotted"
          + ("; beside it, seen from above (x–y)" if spatial else ""))

    force = result["top_force_3d"]
    fig, ax = plt.subplots(figsize=(7, 3.8))
    ax.plot(t, pilot["top_force_magnitude"], "k", label="|F|")
    for c, name in enumerate(AXIS_NAMES):
        if c != OUT_OF_PLANE or np.any(out_of_plane(force) != 0.0):   # y only when recorded
            ax.plot(t, force[:, c], lw=0.9, label=f"F_{name}")
    ax.plot(summary["top_force_peak_t"], summary["top_force_peak"], "rv", ms=8,
            label=f"peak {summary['top_force_peak']:.3g} N at {summary['top_force_peak_t']:.3g} s")
    ax.axhline(0.0, color="0.6", lw=0.5)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("force on the top (N)")
    ax.set_title("force of the line on the drone")
    ax.legend(loc="best", fontsize=8)
    _save(fig, out, "top_force.png", files,
          "force of the line on the drone against time: magnitude and components, peak marked")

    fig, ax = plt.subplots(figsize=(7, 3.8))
    for i, label in ((pilot["peak"], "at the peak top force"), (pilot["end"], "at the end")):
        edges = pilot["s_nodes"][i, :n_nodes[i]]
        tension = result["tension"][i, :n_nodes[i] - 1]
        ax.stairs(tension, edges, baseline=None, label=f"t = {t[i]:.3g} s, {label}")
        ax.plot(0.0, pilot["top_force_magnitude"][i], "k_", ms=14)
    ax.plot([], [], "k_", ms=14, label="|top force| at s = 0")
    if summary["wetted_length_max"] is not None:
        for i in (pilot["peak"], pilot["end"]):
            wet = pilot["wetted_length"][i]
            if wet > 0:
                ax.axvline(length[i] - wet, color="C0", ls=":", lw=0.8)
        ax.plot([], [], color="C0", ls=":", label="water line (on the line)")
    ax.set_xlabel("s, material length from the top (m)")
    ax.set_ylabel("tension (N)")
    ax.set_title("tension along the line")
    ax.legend(loc="best", fontsize=8)
    _save(fig, out, "tension_along_line.png", files,
          "tension against the length from the top, at the peak top force and at the end")

    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    if pilot["wetted_length"] is not None:
        axes[0].plot(t, pilot["wetted_length"])
    else:
        axes[0].text(0.5, 0.5, "no water in this scene", ha="center", va="center",
                     transform=axes[0].transAxes)
    axes[0].set_ylabel("wetted length (m)")
    axes[0].set_title("line under water, and σ* (Eq. 26)")
    axes[1].plot(t, result["sigma_star"], color="C3")
    axes[1].set_ylabel("σ* (–)")
    axes[2].plot(t, length, color="k")
    axes[2].set_ylabel("length out L (m)")
    axes[2].set_xlabel("t (s)")
    speed = axes[2].twinx()
    speed.plot(t, result["payout_speed"], color="C2", lw=0.9)
    speed.set_ylabel("payout (m/s)", color="C2")
    axes[2].set_title(f"the winch: L from {summary['length_out_min']:.4g} to "
                      f"{summary['length_out_max']:.4g} m, {summary['nodes_min']}–"
                      f"{summary['nodes_max']} nodes")
    _save(fig, out, "wetted_sigma.png", files,
          "length of line below the water line (unstretched), σ* (from the recorded body "
          "lengths) and the length out L(t) with the payout speed, against time")


def _plots(result, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    files = {}
    _pilot_plots(result, out, files)
    if "eps_star" not in result:
        return files
    t = result["t"]
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(t, result["eps_star"], label="ε* tip")
    ax.plot(t, result["eps_star_worst_node"], label="ε* worst node", lw=0.8)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("ε* (% of L)")
    ax2 = ax.twinx()
    ax2.plot(t, result["sigma_star"], color="C3", ls="--", label="σ*")
    ax2.set_ylabel("σ* (–)")
    ax.legend(loc="upper left")
    ax2.legend(loc="upper right")
    ax.set_title("distance from the conventional reference (Eq. 25) and σ*")
    _save(fig, out, "eps_sigma.png", files,
          "ε* of the tip and of the worst node against the reference, with σ*")

    fig, axes = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    axes[0].plot(t, vertical(result["top_force"]), label="recorded")
    axes[0].plot(t, vertical(result["top_force_reference"]), ls="--", label="reference")
    axes[0].set_ylabel("top force z (N)")
    axes[0].set_title("top force against the reference, and the boundary speed")
    axes[0].legend()
    axes[1].plot(t, result["alpha"])
    axes[1].set_ylabel("α (m/s)")
    axes[1].set_xlabel("t (s)")
    _save(fig, out, "force_alpha.png", files,
          "the top force's z component, recorded and reference; α against time")
    return files


def _fmt(value):
    return f"{value:.4g}" if isinstance(value, float) else f"{value}"


def _winch_line(summary):
    """The length out and the payout in words."""
    if not summary["winch"]:
        return f"{summary['length_out_start']:.4g} m throughout (the drum locked)"
    return (f"{summary['length_out_start']:.4g} m at the start, {summary['length_out_end']:.4g}"
            f" m at the end ({summary['length_out_min']:.4g} to {summary['length_out_max']:.4g}"
            f" m); payout {summary['payout_speed_min']:.3g} to "
            f"{summary['payout_speed_max']:.3g} m/s; {summary['nodes_min']} to "
            f"{summary['nodes_max']} nodes")


def _report(summary, files, recording):
    lines = [f"# Analysis of `{os.path.basename(recording)}`", ""]
    if "reference_recording" in summary:
        lines += [f"Reference: the recording `{os.path.basename(summary['reference_recording'])}`"
                  ", at the same times and material points.", ""]
    elif "reference_change" in summary:
        state = "converged" if summary["reference_converged"] else "NOT converged"
        change = summary["reference_change"]
        lines += [f"Reference: the scene as one body, N = {summary['reference_elements']} "
                  f"(at the start), {summary['reference_integrator']}, Δt = "
                  f"{summary['reference_dt']:.3g} s at the start, with the recorded top and "
                  f"drum; {state}: "
                  f"its tip moved {'—' if change is None else f'{change:.3g}'} % of L at the "
                  f"last refinement (tolerance {summary['reference_tolerance']:g} %).", ""]
    elif "reference_elements" in summary:
        lines += [f"Reference: conventional ANCF, N = {summary['reference_elements']}, fixed "
                  f"Δt = {summary['reference_dt']:.3g} s.", ""]
    else:
        lines += ["No reference run (`--no-reference`): what the recording itself says.", ""]
    lines += [f"- Peak top force: {summary['top_force_peak']:.4g} N at "
              f"t = {summary['top_force_peak_t']:.4g} s.",
              f"- Peak tension: {summary['tension_peak']:.4g} N, "
              f"{summary['tension_peak_s']:.3g} m from the top, at "
              f"t = {summary['tension_peak_t']:.4g} s."]
    if summary["wetted_length_max"] is not None:
        lines.append(f"- Wetted length: {summary['wetted_length_min']:.4g} to "
                     f"{summary['wetted_length_max']:.4g} m.")
    lines.append(f"- Length out L(t): {_winch_line(summary)}.")
    lines += ["", "| quantity | value |", "|---|---|"]
    lines += [f"| {key} | {_fmt(value)} |" for key, value in summary.items()]
    lines += ["", "ε* is Eq. (25) in % of the length out L(t), between points of equal material "
              "coordinate from the payload end; σ* is Eq. (26) from the recorded body lengths. "
              "Lengths along the line are unstretched (material) lengths.", "", "## Plots", ""]
    for fname, what in files.items():
        lines += [f"- `{fname}`: {what}.", "", f"![{fname}]({fname})", ""]
    return "\n".join(lines)


def sweep_parser():
    """The command line of `vbvfe-analyze sweep`."""
    ap = argparse.ArgumentParser(
        prog="vbvfe-analyze sweep",
        description="ε* against σ* on model I (Figs. 11-13). The swept model uses the "
                    "simulator's VFE kinetic energy (ale) unless asked otherwise; the paper's "
                    "study, Eq. (16) as printed, is --vfe paper.")
    ap.add_argument("--alphas", type=float, nargs="+", default=[-0.4, -0.2, -0.1, 0.1, 0.2, 0.4],
                    help="boundary speeds α (m/s)")
    ap.add_argument("--times", type=float, nargs="+", default=[0.5, 1.0, 1.5, 2.0],
                    help="times at which ε* and σ* are taken (s)")
    ap.add_argument("--axial", choices=["mean-length", "paper"], default="mean-length")
    ap.add_argument("--vfe", choices=["ale", "paper"], default="ale",
                    help="VFE kinetic energy of the swept model: ale (default, as in vbvfe-sim "
                         "and sim_node) or paper (Eq. 16 as printed: reproduces the paper's "
                         "Figs. 11-13 study, not its accuracy)")
    ap.add_argument("--elements", type=int, default=20,
                    help="N per body of VB-VFE, against the conventional ANCF with 2N "
                         "(default 20: the paper's 20 + 20 against 40)")
    ap.add_argument("--workers", type=int, help="processes (default: one per core)")
    ap.add_argument("--scheduler", help="run on a Dask cluster: its scheduler's address "
                                        "(tcp://host:8786); needs the package `distributed`")
    ap.add_argument("--out", default="sweep", help="output folder")
    return ap


def sweep_main(argv):
    from .sweep import run_sweep
    args = sweep_parser().parse_args(argv)
    try:
        result = run_sweep(args.alphas, args.times, axial=args.axial, workers=args.workers,
                           vfe=args.vfe, scheduler=args.scheduler, elements=args.elements)
    except (ValueError, RuntimeError) as exc:
        print(f"vbvfe-analyze sweep: {exc}", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "sweep.json"), "w") as f:
        json.dump(result, f, indent=2)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    sigma = np.array([p["sigma_star"] for p in result["points"]])
    eps = np.array([p["eps_star"] for p in result["points"]])
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.scatter(sigma, eps, s=12)
    x = np.linspace(0, sigma.max(), 20)
    ax.plot(x, result["slope"] * x + result["intercept"], "k--",
            label=f"ε* = {result['slope']:.3g} σ* + {result['intercept']:.3g}")
    ax.set_xlabel("σ*")
    ax.set_ylabel("ε* (% of L)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "eps_vs_sigma.png"), dpi=110)
    print(f"{args.out}: slope {result['slope']:.4g} %/σ*, intercept {result['intercept']:.3g} %, "
          f"r = {result['correlation']:.3f}; σ* < 0.38 ⇒ ε* < 5 %: "
          f"{result['paper_check']['holds']}")
    return 0


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] == "sweep":
        return sweep_main(argv[1:])
    ap = argparse.ArgumentParser(prog="vbvfe-analyze", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("recording", help="a recording written by vbvfe-sim (.mcap)")
    ap.add_argument("--out", help="output folder (default: RECORDING_analysis)")
    ap.add_argument("--reference-elements", type=int, help="N of the ANCF reference")
    ap.add_argument("--reference-dt", type=float, help="fixed step of the reference (s)")
    ap.add_argument("--reference-tolerance", type=float, metavar="PCT",
                    help="refine the reference (elements × 2, step ÷ 2) until its tip moves "
                         "less than this (%% of L); default with a winch 1e-3, and no "
                         "refinement with the drum locked")
    ap.add_argument("--reference-levels", type=int, metavar="K",
                    help="at most K reference runs when refining (default 2: 2N and 4N)")
    ap.add_argument("--reference-integrator", choices=["rk4", "generalized-alpha", "other"],
                    help="the reference's integrator (other: the one the recording did not "
                         "use); default rk4")
    ap.add_argument("--save-reference", metavar="MCAP", help="also record the reference run")
    ap.add_argument("--reference-recording", metavar="MCAP",
                    help="compare against this recording of the same scene (samples at the "
                         "same times) instead of re-simulating a reference")
    ap.add_argument("--no-reference", action="store_true",
                    help="no reference run: only what the recording itself gives (top force, "
                         "tension, wetted length, σ*)")
    args = ap.parse_args(argv)
    out = args.out or os.path.splitext(args.recording)[0] + "_analysis"
    os.makedirs(out, exist_ok=True)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            result = analyse_recording(args.recording, args.reference_elements,
                                       args.reference_dt, progress=_progress,
                                       save_reference=args.save_reference,
                                       reference=not args.no_reference,
                                       reference_recording=args.reference_recording,
                                       reference_tolerance=args.reference_tolerance,
                                       reference_levels=args.reference_levels,
                                       reference_integrator_choice=args.reference_integrator)
        except (OSError, ValueError, RuntimeError) as exc:
            print(f"vbvfe-analyze: {exc}", file=sys.stderr)
            return 2
    for w in caught:
        print(f"vbvfe-analyze: warning: {w.message}", file=sys.stderr)
    summary = result["summary"]
    files = _plots(result, out)
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write(_report(summary, files, args.recording))
    print(f"{out}: peak top force {summary['top_force_peak']:.4g} N at "
          f"{summary['top_force_peak_t']:.4g} s, peak tension {summary['tension_peak']:.4g} N, "
          f"σ* max {summary['sigma_star_max']}")
    print(f"{out}: length out {_winch_line(summary)}")
    if "eps_star_max" in summary:
        print(f"{out}: ε* max {summary['eps_star_max']:.3g} % (tip), worst node "
              f"{summary['eps_star_worst_node_max']:.3g} %, "
              f"top force error max {summary['top_force_error_max']:.3g} N")
    return 0


if __name__ == "__main__":
    sys.exit(main())
