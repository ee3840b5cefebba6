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


def nodes_material(length, boundary, counts):
    """(n, n_nodes) material coordinates of every sample's nodes (L_A from /tether/boundary)."""
    return np.array([material_points(length, boundary[i, 0] if n_b else length, n_a, n_b)
                     for i, (n_a, n_b) in enumerate(counts)])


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
    material length whose height, linear between its end nodes, is below `level`."""
    s, z, level = np.asarray(s), np.asarray(z), np.asarray(level)[..., None]
    ds = np.diff(s, axis=-1)
    d0, d1 = level - z[..., :-1], level - z[..., 1:]           # depth of each end
    both = (d0 > 0) & (d1 > 0)
    one = (d0 > 0) ^ (d1 > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        frac = np.where(one, np.maximum(d0, d1) / np.abs(d0 - d1), 0.0)
    return np.sum(ds * np.where(both, 1.0, frac), axis=-1)


def pilot_quantities(t, nodes, tension, top_force, boundary, counts, length, level_at=None):
    """The pilot's view of a recording (complete samples only).

    :param t: (n,) s;  nodes: (n, n_nodes, 3) m;  tension: (n, n_el) N (per element, from the
        top);  top_force: (n, 3) N, the force of the line on the top;  boundary: (n, 6) as
        recorded;  counts: (N_A, N_B) per sample (:func:`sample_bodies`);  length: L (m);
        level_at: the scenario's water level against t, or None without water.
    :returns: dict of arrays (``top_force_magnitude``, ``s_nodes``, ``s_elements``,
        ``wetted_length`` or None, ``peak``, ``end``: sample indices) and ``summary``.
    """
    t = np.asarray(t, dtype=float)
    top_force = np.asarray(top_force, dtype=float)
    tension = np.asarray(tension, dtype=float)
    if len(t) == 0:
        raise ValueError("no sample to analyse")
    if not (np.all(np.isfinite(top_force)) and np.all(np.isfinite(tension))):
        raise ValueError("the top force or the tension is missing or not finite in a sample")
    s_nodes = nodes_material(length, boundary, counts)
    if s_nodes.shape[1] != tension.shape[1] + 1:
        raise ValueError(f"{tension.shape[1]} tensions for {s_nodes.shape[1]} nodes: "
                         "the tension is one value per element")
    s_elements = 0.5 * (s_nodes[:, 1:] + s_nodes[:, :-1])
    magnitude = np.linalg.norm(top_force, axis=1)
    peak = int(np.argmax(magnitude))
    i_t, k_t = np.unravel_index(int(np.argmax(tension)), tension.shape)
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
    }
    return {"top_force_magnitude": magnitude, "s_nodes": s_nodes, "s_elements": s_elements,
            "wetted_length": wet, "peak": peak, "end": len(t) - 1, "summary": summary}
