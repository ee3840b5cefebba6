"""What a pilot reads off a recording: the top force and its peak, the tension along the line,
the length of line under water, σ*.  Arrays in, arrays out (no files, no plots)."""
import numpy as np

from ..embedding import height


def material_points(length, l_a, n_a, n_b):
    """Material coordinates s_k (m from the top, unstretched) of the recorded nodes: N_A equal
    elements over [0, L_A] and N_B over [L_A, L]; one body (n_b = 0) spans [0, L]."""
    if not n_b:
        return np.linspace(0.0, length, n_a + 1)
    return np.r_[np.linspace(0.0, l_a, n_a + 1), l_a + np.linspace(0.0, length - l_a, n_b + 1)[1:]]


def sample_bodies(bodies, elements):
    """(N_A, N_B) of each sample from /tether/bodies, or the scenario's counts where a sample
    has none (older recordings); one body all under water (N_A = 0) as (N_B, 0)."""
    n_a0, n_b0 = (elements[0], elements[1]) if len(elements) == 2 else (elements[0], 0)
    out = []
    for row in bodies:
        n_a, n_b = (n_a0, n_b0) if np.isnan(row[0]) else (int(row[0]), int(row[1]))
        out.append((n_b, 0) if n_a == 0 else (n_a, n_b))
    return out


def nodes_material(length, boundary, counts, width=None):
    """(n, width) material coordinates (m from the top) of every sample's nodes, from its own
    length out L(t) (`length`: (n,), or one number for all) and L_A (/tether/boundary);
    a sample of fewer nodes than `width` (default: the most of any sample) is padded with
    NaN."""
    length = np.broadcast_to(np.asarray(length, dtype=float), (len(counts),))
    width = width or max(n_a + n_b + 1 for n_a, n_b in counts)
    out = np.full((len(counts), width), np.nan)
    for i, (n_a, n_b) in enumerate(counts):
        out[i, :n_a + n_b + 1] = material_points(length[i], boundary[i, 0] if n_b else length[i],
                                                 n_a, n_b)
    return out


def sigma_star(length, l_a, l_b, alpha, payout, counts, gravity):
    """σ* of Eq. (26) at every sample from the bodies' own lengths as recorded:
    σ* = (α_s/√(L g))(α_s t/L_s) with α_s t written as L_s(t) − L_s(t_0), as the model does
    (a time table of α is covered), and L the length out L(t).  s is the body shorter now,
    α_s its rate dL_s/dt: α for body A, L̇ − α (the payout less α) for body B, since
    L_A + L_B = L; with one body, the body is the whole line and α_s the payout (0 with the
    drum locked, as the model's σ*).  t_0 is the first sample of the stretch with that number
    of bodies (the birth of body B sets the model's L_A(0) too; moving elements between the
    bodies does not).

    :param length, l_a, l_b, alpha, payout: (n,) as recorded (L(t), L_A, L_B in m; α, L̇ in
        m/s);  counts: (N_A, N_B) per sample (:func:`sample_bodies`);  gravity: g (m/s²).
    """
    out = np.zeros(len(counts))
    if gravity <= 0.0:
        return np.full(len(counts), np.nan)
    start = 0
    for i, (_, n_b) in enumerate(counts):
        if i and (n_b > 0) != (counts[i - 1][1] > 0):
            start = i
        if n_b == 0:
            ls, ls0, rate = length[i], length[start], payout[i]
        elif l_a[i] <= l_b[i]:
            ls, ls0, rate = l_a[i], l_a[start], alpha[i]
        else:
            ls, ls0, rate = l_b[i], l_b[start], payout[i] - alpha[i]
        out[i] = abs(rate) * abs(ls - ls0) / (np.sqrt(length[i] * gravity) * ls)
    return out


def water_level(t, nodes_z, boundary, counts, level_at):
    """The water level of each sample: the recording's own where there are two bodies (the
    junction's height less its recorded offset above the water, /tether/boundary[5]), else
    level_at(t) of the scenario."""
    out = np.array([level_at(ti) for ti in t])
    for i, (n_a, n_b) in enumerate(counts):
        if n_b:
            out[i] = nodes_z[i, n_a] - boundary[i, 5]
    return out


def wetted_length(s, z, level):
    """Length of line (m, unstretched) below the water line: per element, the part of its
    material length whose height, linear between its end nodes, is below `level`.  Padded
    nodes (NaN, a sample of fewer nodes) count for nothing."""
    s, z, level = np.asarray(s), np.asarray(z), np.asarray(level)[..., None]
    ds = np.diff(s, axis=-1)
    d0, d1 = level - z[..., :-1], level - z[..., 1:]           # depth of each end
    both = (d0 > 0) & (d1 > 0)
    one = (d0 > 0) ^ (d1 > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        frac = np.where(one, np.maximum(d0, d1) / np.abs(d0 - d1), 0.0)
    return np.nansum(ds * np.where(both, 1.0, frac), axis=-1)


def pilot_quantities(t, nodes, tension, top_force, boundary, counts, length, level_at=None,
                     payout=None):
    """The pilot's view of a recording (complete samples only).

    :param t: (n,) s;  nodes: (n, n_nodes, 3) m;  tension: (n, n_el) N (per element, from the
        top);  top_force: (n, 3) N, the force of the line on the top;  boundary: (n, ≥ 6) as
        recorded;  counts: (N_A, N_B) per sample (:func:`sample_bodies`): sample i holds
        N_A + N_B + 1 nodes and N_A + N_B tensions, the rest of its row is padding (NaN);
        length: the length out L(t) (m), (n,) or one number;  level_at: the scenario's water
        level against t, or None without water;  payout: the drum's payout speed (m/s, (n,)),
        or None for a locked drum.
    :returns: dict of arrays (``top_force_magnitude``, ``s_nodes``, ``s_elements`` (padded
        with NaN like the samples), ``wetted_length`` or None, ``peak``, ``end``: sample
        indices) and ``summary``.
    """
    t = np.asarray(t, dtype=float)
    top_force = np.asarray(top_force, dtype=float)
    tension = np.asarray(tension, dtype=float)
    length = np.broadcast_to(np.asarray(length, dtype=float), t.shape)
    payout = np.zeros_like(t) if payout is None else np.asarray(payout, dtype=float)
    if len(t) == 0:
        raise ValueError("no sample to analyse")
    s_nodes = nodes_material(length, boundary, counts, width=tension.shape[1] + 1)
    s_elements = 0.5 * (s_nodes[:, 1:] + s_nodes[:, :-1])
    own = np.isfinite(s_elements)                  # each sample's own elements
    if max(n_a + n_b for n_a, n_b in counts) > tension.shape[1]:
        raise ValueError(f"{tension.shape[1]} tensions for up to "
                         f"{max(n_a + n_b for n_a, n_b in counts) + 1} nodes: "
                         "the tension is one value per element")
    if not (np.all(np.isfinite(top_force)) and np.all(np.isfinite(tension[own]))):
        raise ValueError("the top force or the tension is missing or not finite in a sample")
    magnitude = np.linalg.norm(top_force, axis=1)
    peak = int(np.argmax(magnitude))
    i_t, k_t = np.unravel_index(int(np.argmax(np.where(own, tension, -np.inf))), tension.shape)
    wet = None
    if level_at is not None:
        level = water_level(t, height(nodes), boundary, counts, level_at)
        wet = wetted_length(s_nodes, height(nodes), level)
    summary = {
        "top_force_peak": float(magnitude[peak]),
        "top_force_peak_t": float(t[peak]),
        "tension_peak": float(tension[i_t, k_t]),
        "tension_peak_s": float(s_elements[i_t, k_t]),
        "tension_peak_t": float(t[i_t]),
        "wetted_length_min": None if wet is None else float(wet.min()),
        "wetted_length_max": None if wet is None else float(wet.max()),
        # the winch: the length out L(t) (constant with the drum locked) and its payout
        "length_out_min": float(length.min()),
        "length_out_max": float(length.max()),
        "length_out_start": float(length[0]),
        "length_out_end": float(length[-1]),
        "payout_speed_min": float(payout.min()),
        "payout_speed_max": float(payout.max()),
    }
    return {"top_force_magnitude": magnitude, "s_nodes": s_nodes, "s_elements": s_elements,
            "wetted_length": wet, "peak": peak, "end": len(t) - 1, "summary": summary}
