"""Element constants and the element force kernel against their closed forms."""
import numpy as np
import pytest

from analytical import K_AXIAL, K_BEND, LOAD, MASS
from vbvfe_ros.model import Tether, TetherParams, element
from vbvfe_ros.model import _kernels as K


def test_constants_by_quadrature_match_closed_forms():
    np.testing.assert_allclose(element.MASS, MASS, rtol=0, atol=1e-15)
    np.testing.assert_allclose(element.K_AXIAL, K_AXIAL, rtol=0, atol=1e-14)
    np.testing.assert_allclose(element.K_BEND, K_BEND, rtol=0, atol=1e-12)
    np.testing.assert_allclose(element.LOAD, LOAD, rtol=0, atol=1e-15)


def _one_element(axial):
    p = TetherParams(length=2.0, diameter=0.01, density=1000.0, youngs_modulus=1e7,
                     elements=(1,), dt=1e-5, gravity=9.81, axial=axial, compression=True)
    return Tether(p)


@pytest.mark.parametrize("axial", ["mean-length", "paper"])
def test_force_kernel_equals_matrix_form(axial):
    """The written-out kernel equals Eq. (16) with the 4x4 quadrature matrices."""
    t = _one_element(axial)
    p = t.params
    rng = np.random.default_rng(3)
    l = p.length
    q = np.array([[0.0, 0.0], [0.9, -0.5], [1.3, -1.2], [0.2, -1.1]]) + 0.05 * rng.standard_normal((4, 2))
    e = np.array([q[0], l * q[1], q[2], l * q[3]])             # (4, 2): rows of Eq. (4)
    lens = np.zeros(K.NW)
    lens[0] = l
    f = np.zeros((4, 2))
    tension = np.zeros(1)
    K._element_forces(q, np.zeros_like(q), t.P, t.I, lens, f, tension, np.zeros((22, 4)), False)

    ea, ei, m = p.axial_stiffness, p.bending_stiffness, p.mass_per_length * l
    if axial == "mean-length":
        s = np.sqrt(np.sum(e * (element.K_AXIAL @ e)))
        cax = ea / l * (s - l) / s
    else:
        d = np.linalg.norm(e[2] - e[0])
        cax = ea / l * (d - l) / d
    r = cax * element.K_AXIAL @ e + ei / l**3 * element.K_BEND @ e
    r[:, 1] += m * p.gravity * element.LOAD
    expected = -np.array([r[0], l * r[1], r[2], l * r[3]])     # Tᵀ, moved to the right
    np.testing.assert_allclose(f, expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())


def test_mean_length_force_is_the_gradient_of_the_energy_and_paper_form_is_not():
    """DESIGN §2.1: the mean-length force is -∂U/∂q of ½(EA/l)(s-l)² + bending + gravity;
    the printed Eq. (17) is not the gradient of any energy once the element bends."""
    rng = np.random.default_rng(7)
    q0 = np.array([[0.0, 0.0], [0.6, -0.8], [1.1, -1.6], [0.3, -0.95]]) + 0.1 * rng.standard_normal((4, 2))

    def force_and_gradient(axial):
        t = _one_element(axial)
        lens = np.zeros(K.NW)
        lens[0] = t.params.length
        f = np.zeros((4, 2))
        K._element_forces(q0, np.zeros_like(q0), t.P, t.I, lens, f, np.zeros(1), np.zeros((22, 4)), False)
        grad = np.zeros_like(q0)
        out = np.zeros(4)
        for i in range(4):
            for c in range(2):
                for sign in (1, -1):
                    q = q0.copy()
                    q[i, c] += sign * 1e-6
                    K._energy(0.0, q, np.zeros_like(q), t.P, t.I, t.sch_t, t.sch_la,
                              t.sch_alpha, np.zeros(K.NW), out)
                    grad[i, c] += sign * out[1:].sum() / 2e-6
        return f, grad

    f, grad = force_and_gradient("mean-length")
    np.testing.assert_allclose(f, -grad, rtol=1e-5, atol=1e-6 * np.abs(f).max())
    f, grad = force_and_gradient("paper")
    assert np.abs(f + grad).max() > 1e-3 * np.abs(f).max()
