"""Closed-form solutions the model is tested against (no output of the code itself)."""
import math

from scipy.optimize import brentq

# DESIGN §2.1: element matrices of the cubic Hermite cable element, slopes scaled by l_e.
MASS = [[156 / 420, 22 / 420, 54 / 420, -13 / 420], [22 / 420, 4 / 420, 13 / 420, -3 / 420],
        [54 / 420, 13 / 420, 156 / 420, -22 / 420], [-13 / 420, -3 / 420, -22 / 420, 4 / 420]]
K_AXIAL = [[36 / 30, 3 / 30, -36 / 30, 3 / 30], [3 / 30, 4 / 30, -3 / 30, -1 / 30],
           [-36 / 30, -3 / 30, 36 / 30, -3 / 30], [3 / 30, -1 / 30, -3 / 30, 4 / 30]]
K_BEND = [[12, 6, -12, 6], [6, 4, -6, 2], [-12, -6, 12, -6], [6, 2, -6, 4]]
LOAD = [1 / 2, 1 / 12, 1 / 2, -1 / 12]


def elastic_catenary_sag(length, span, weight_per_length, ea):
    """Irvine (Cable Structures, 1981): midspan sag of an elastic cable of unstretched length
    `length` hung between two supports at the same height `span` apart."""
    w = weight_per_length
    weight = w * length

    def span_error(h):
        return h * length / ea + 2 * h / w * math.asinh(weight / (2 * h)) - span

    h = brentq(span_error, 1e-9 * weight, 1e9 * weight)
    return weight * length / (8 * ea) + h / w * (math.sqrt(1 + (weight / (2 * h)) ** 2) - 1)


def bounce_beta(tether_mass, payload_mass):
    """Lowest root of β tan β = m_tether / m_payload: the axial mode of a bar fixed at the top
    with a tip mass, ω = β √(E/ρ) / L."""
    ratio = tether_mass / payload_mass
    return brentq(lambda b: b * math.tan(b) - ratio, 1e-12, math.pi / 2 - 1e-12)


def hover_top_force(values, top_z, g=9.81):
    """Static pull on the drone of a vertical line hanging from top_z into still water, the
    payload fully under water: the weight of the line in air and in water and of the payload,
    less the buoyancy of the submerged line and payload.  `values`: sim_node parameters.
    (The line's strain, 3e-3 here, shortens the air part by that fraction: 2e-5 of the pull.)"""
    area = math.pi * values["tether.diameter"] ** 2 / 4
    rho, rho_w = values["tether.density"], values["water.density"]
    length = values["tether.length"]
    l_air = top_z - values["water.level"]
    return g * (rho * area * l_air + (rho - rho_w) * area * (length - l_air)
                + values["bottom.mass"] - rho_w * values["bottom.volume"])
