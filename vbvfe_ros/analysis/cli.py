"""vbvfe-analyze: how far the recorded model was from a fine conventional ANCF reference.

    vbvfe-analyze RECORDING.mcap [--out DIR] [--reference-elements N] [--reference-dt DT]
                  [--save-reference REF.mcap]
    vbvfe-analyze sweep [--alphas A ...] [--times T ...] [--axial FORM] [--workers N]
                        [--scheduler tcp://HOST:8786]

Writes DIR/summary.json, PNG plots and DIR/report.md (DIR defaults to RECORDING's name with
`_analysis`)."""
import argparse
import json
import os
import sys
import warnings

import numpy as np

from .compare import analyse_recording


def _progress(i, n):
    if i == n or i % max(1, n // 50) == 0:
        bar = "#" * int(40 * i / n)
        print(f"\rre-simulating the reference [{bar:<40s}] {i}/{n}", end="", file=sys.stderr,
              flush=True)
        if i == n:
            print(file=sys.stderr)


def _plots(result, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = result["t"]
    files = {}
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(t, result["eps_star"], label="ε* tip")
    ax.plot(t, result["eps_star_worst_node"], label="ε* worst node", lw=0.8)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("ε* (% of L)")
    ax2 = ax.twinx()
    ax2.plot(t, result["sigma_star"], color="C3", ls="--", label="σ*")
    ax2.set_ylabel("σ*")
    ax.legend(loc="upper left")
    ax2.legend(loc="upper right")
    files["eps_sigma"] = "eps_sigma.png"
    fig.tight_layout()
    fig.savefig(os.path.join(out, files["eps_sigma"]), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5, 5))
    nodes = result["nodes"]
    for i in np.linspace(0, len(t) - 1, min(11, len(t))).astype(int):
        ax.plot(nodes[i, :, 0], nodes[i, :, 1], lw=1)
    scenario = result["scenario"]
    if scenario.water is not None:
        ax.axhline(scenario.water.level_at(0.0), color="C0", ls=":", label="water line")
        ax.legend()
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_title("tether snapshots")
    files["snapshots"] = "snapshots.png"
    fig.tight_layout()
    fig.savefig(os.path.join(out, files["snapshots"]), dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    axes[0].plot(t, result["top_force"][:, 1], label="recorded")
    axes[0].plot(t, result["top_force_reference"][:, 1], ls="--", label="reference")
    axes[0].set_ylabel("top force z (N)")
    axes[0].legend()
    axes[1].plot(t, result["alpha"])
    axes[1].set_ylabel("α (m/s)")
    axes[1].set_xlabel("t (s)")
    files["force_alpha"] = "force_alpha.png"
    fig.tight_layout()
    fig.savefig(os.path.join(out, files["force_alpha"]), dpi=110)
    plt.close(fig)
    return files


def _report(summary, files, recording):
    lines = [f"# Analysis of `{os.path.basename(recording)}`", "",
             f"Reference: conventional ANCF, N = {summary['reference_elements']}, fixed "
             f"Δt = {summary['reference_dt']:.3g} s.", "",
             "| quantity | value |", "|---|---|"]
    for key in ("eps_star_max", "eps_star_final", "eps_star_worst_node_max", "sigma_star_max",
                "top_force_error_max", "samples", "truncated", "wall_s"):
        value = summary[key]
        lines.append(f"| {key} | {value:.4g} |" if isinstance(value, float) else
                     f"| {key} | {value} |")
    lines += ["", "ε* is Eq. (25) in % of L; σ* is Eq. (26).", ""]
    lines += [f"![{name}]({fname})" for name, fname in files.items()]
    return "\n".join(lines) + "\n"


def sweep_main(argv):
    from .sweep import run_sweep
    ap = argparse.ArgumentParser(prog="vbvfe-analyze sweep",
                                 description="ε* against σ* on model I (Figs. 11-13)")
    ap.add_argument("--alphas", type=float, nargs="+", default=[-0.4, -0.2, -0.1, 0.1, 0.2, 0.4],
                    help="boundary speeds α (m/s)")
    ap.add_argument("--times", type=float, nargs="+", default=[0.5, 1.0, 1.5, 2.0],
                    help="times at which ε* and σ* are taken (s)")
    ap.add_argument("--axial", choices=["mean-length", "paper"], default="mean-length")
    ap.add_argument("--vfe", choices=["paper", "ale"], default="paper",
                    help="VFE kinetic energy of the swept model (the paper's study: paper)")
    ap.add_argument("--workers", type=int, help="processes (default: one per core)")
    ap.add_argument("--scheduler", help="run on a Dask cluster: its scheduler's address "
                                        "(tcp://host:8786); needs the package `distributed`")
    ap.add_argument("--out", default="sweep", help="output folder")
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    result = run_sweep(args.alphas, args.times, axial=args.axial, workers=args.workers,
                       vfe=args.vfe, scheduler=args.scheduler)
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
    ap.add_argument("--save-reference", metavar="MCAP", help="also record the reference run")
    args = ap.parse_args(argv)
    out = args.out or os.path.splitext(args.recording)[0] + "_analysis"
    os.makedirs(out, exist_ok=True)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            result = analyse_recording(args.recording, args.reference_elements,
                                       args.reference_dt, progress=_progress,
                                       save_reference=args.save_reference)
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
    print(f"{out}: ε* max {summary['eps_star_max']:.3g} % (tip), worst node "
          f"{summary['eps_star_worst_node_max']:.3g} %, σ* max {summary['sigma_star_max']}, "
          f"top force error max {summary['top_force_error_max']:.3g} N")
    return 0


if __name__ == "__main__":
    sys.exit(main())
