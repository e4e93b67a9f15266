"""Kernels: normalisation, compact support, gradient and Laplacian consistency (2-D and 3-D)."""
import math

import numpy as np
import pytest

from solver.kernels import (MULLER, WENDLAND, kernel_constants, kernel_f, kernel_lap, kernel_w,
                            spiky_w)

H = 0.7


def radial_integral(fun, dim, n=20000):
    r = (np.arange(n) + 0.5) * H / n
    shell = 2 * math.pi * r if dim == 2 else 4 * math.pi * r * r
    return float(np.sum([fun(q) for q in r] * shell) * H / n)


@pytest.mark.parametrize("kernel", [WENDLAND, MULLER])
@pytest.mark.parametrize("dim", [2, 3])
def test_normalised(kernel, dim):
    c = kernel_constants(kernel, dim, H)
    assert radial_integral(lambda r: kernel_w(kernel, r, H, c), dim) == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize("dim", [2, 3])
def test_spiky_normalised(dim):
    assert radial_integral(lambda r: spiky_w(r, H, dim), dim) == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize("kernel", [WENDLAND, MULLER])
@pytest.mark.parametrize("dim", [2, 3])
def test_compact_support_and_positive(kernel, dim):
    c = kernel_constants(kernel, dim, H)
    for r in (H, 1.0001 * H, 2 * H):
        assert kernel_w(kernel, r, H, c) == 0.0
        assert kernel_f(kernel, r, H, c) == 0.0
        assert kernel_lap(kernel, r, H, c) == 0.0
    rs = np.linspace(0, 0.999 * H, 50)
    assert all(kernel_w(kernel, r, H, c) > 0 for r in rs)
    assert all(kernel_f(kernel, r, H, c) >= 0 for r in rs[1:])


@pytest.mark.parametrize("dim", [2, 3])
def test_symmetry(dim):
    """W depends on |r| only, so W(r) = W(-r); the pair gradient is antisymmetric."""
    c = kernel_constants(WENDLAND, dim, H)
    rvec = np.array([0.21, -0.13, 0.05][:dim])
    r = np.linalg.norm(rvec)
    grad_ij = -kernel_f(WENDLAND, r, H, c) * rvec
    grad_ji = -kernel_f(WENDLAND, r, H, c) * (-rvec)
    np.testing.assert_allclose(grad_ij, -grad_ji)


@pytest.mark.parametrize("dim", [2, 3])
def test_gradient_matches_finite_differences(dim):
    eps = 1e-6
    cw = kernel_constants(WENDLAND, dim, H)
    cm = kernel_constants(MULLER, dim, H)
    for r in np.linspace(0.05, 0.95, 10) * H:
        dW = (kernel_w(WENDLAND, r + eps, H, cw) - kernel_w(WENDLAND, r - eps, H, cw)) / (2 * eps)
        assert -kernel_f(WENDLAND, r, H, cw) * r == pytest.approx(dW, rel=1e-5)
        # the paper's set takes the gradient of the spiky kernel (eq. 18)
        dS = (spiky_w(r + eps, H, dim) - spiky_w(r - eps, H, dim)) / (2 * eps)
        assert -kernel_f(MULLER, r, H, cm) * r == pytest.approx(dS, rel=1e-5)


@pytest.mark.parametrize("kernel", [WENDLAND, MULLER])
@pytest.mark.parametrize("dim", [2, 3])
def test_laplacian_second_moment(kernel, dim):
    """lap f ~ sum V (f_j - f_i) L needs (1/2) int L r^2/dim dV = 1 (exact for f = r^2)."""
    c = kernel_constants(kernel, dim, H)
    val = radial_integral(lambda r: 0.5 * kernel_lap(kernel, r, H, c) * r * r / dim, dim)
    assert val == pytest.approx(1.0, abs=1e-4)


def test_bad_dim_and_support():
    with pytest.raises(ValueError, match="dim"):
        kernel_constants(WENDLAND, 4, H)
    with pytest.raises(ValueError, match="H"):
        kernel_constants(WENDLAND, 2, -1.0)
