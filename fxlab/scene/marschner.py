"""Marschner hair scattering as two lookup tables (GPU Gems 2 ch. 23, Nalu), and the lobes they hold.

S(wi, wr) = sum over p in R, TT, TRT of M_p(theta_h) N_p(theta_d, phi) / cos^2 theta_d (TECHNIQUES §8).

M table over (sin theta_i, sin theta_r) in [-1, 1]^2: rgb = M_R, M_TT, M_TRT at
theta_h = (theta_i + theta_r) / 2, each a unit-area Gaussian of width beta_p around alpha_p;
a = cos theta_d, theta_d = (theta_r - theta_i) / 2.

N table over (cos phi in [-1, 1], cos theta_d in [0, 1]): rgb = N_R, N_TT, N_TRT for a grey
absorption sigma_a (the shader tints TT and TRT by the hair colour). N_p is the azimuthal
distribution of paths through a circular cross-section of index eta' (Bravais): each offset h
in [-1, 1] leaves at phi_p(h) = 2 p gamma_t - 2 gamma_i + p pi with attenuation A_p(h); the
table is the histogram of A_p(h) dh / 2 over phi (folded to |phi|, since N is even in phi),
computed from dense h samples instead of Marschner's cubic root-finding, so caustics come out
as finite peaks. Fresnel is the unpolarised dielectric formula with eta' (a stated
simplification of the eta'/eta'' pair).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

F64 = NDArray[np.float64]
F32 = NDArray[np.float32]


Triple = tuple[float, float, float]


def lobe_shifts(alpha_r_deg: float, beta_r_deg: float) -> tuple[Triple, Triple]:
    """(alpha_R, alpha_TT, alpha_TRT), (beta_R, beta_TT, beta_TRT) in radians from the R lobe's values."""
    a, b = math.radians(alpha_r_deg), math.radians(beta_r_deg)
    return (a, -a / 2, -3 * a / 2), (b, b / 2, 2 * b)


def m_lobe(theta_h: F64, alpha: float, beta: float) -> F64:
    """A unit-area Gaussian in theta_h: exp(-(theta_h - alpha)^2 / (2 beta^2)) / (beta sqrt(2 pi))."""
    x = np.asarray(theta_h) - alpha
    out: F64 = np.exp(-(x**2) / (2 * beta * beta)) / (beta * math.sqrt(2 * math.pi))
    return out


def m_table(size: int, alpha_r_deg: float = -7.5, beta_r_deg: float = 7.5) -> F32:
    """[size][size][4]: row = sin theta_r, column = sin theta_i, both at texel centres of [-1, 1]."""
    s = -1 + (np.arange(size) + 0.5) * 2 / size
    si, sr = np.meshgrid(s, s)
    ti, tr = np.arcsin(si), np.arcsin(sr)
    th, td = (ti + tr) / 2, (tr - ti) / 2
    alphas, betas = lobe_shifts(alpha_r_deg, beta_r_deg)
    out = np.zeros((size, size, 4))
    for k in range(3):
        out[..., k] = m_lobe(th, alphas[k], betas[k])
    out[..., 3] = np.cos(td)
    return out.astype(np.float32)


def fresnel(eta: F64 | float, cos_i: F64) -> F64:
    """Unpolarised dielectric Fresnel reflectance entering a medium of relative index eta (1 on total reflection)."""
    cos_i = np.clip(np.abs(cos_i), 0.0, 1.0)
    sin_t2 = (1 - cos_i**2) / np.asarray(eta) ** 2
    cos_t = np.sqrt(np.clip(1 - sin_t2, 0.0, 1.0))
    rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t)
    rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t)
    out: F64 = np.where(sin_t2 >= 1, 1.0, 0.5 * (rs**2 + rp**2))
    return out


def n_lobes(phi: F64, cos_theta_d: float, eta: float = 1.55, sigma_a: float = 0.3, samples: int = 8000) -> F64:
    """(3, len(phi)) N_R, N_TT, N_TRT at |phi| in [0, pi] (the bins' centres must be uniform)."""
    sin_d = math.sqrt(max(0.0, 1 - cos_theta_d**2))
    cos_d = max(cos_theta_d, 1e-4)
    eta_p = math.sqrt(eta * eta - sin_d * sin_d) / cos_d
    cos_t = math.sqrt(max(1e-8, 1 - (sin_d / eta) ** 2))
    h = -1 + (np.arange(samples) + 0.5) * 2 / samples
    gi = np.arcsin(h)
    gt = np.arcsin(h / eta_p)
    f_in = fresnel(eta_p, np.cos(gi))
    f_out = fresnel(1 / eta_p, np.cos(gt))
    trans = np.exp(-2 * sigma_a / cos_t * (1 + np.cos(2 * gt)))
    width = math.pi / len(phi)
    edges = np.concatenate([phi - width / 2, [phi[-1] + width / 2]])
    out = np.zeros((3, len(phi)))
    for p in range(3):
        exit_phi = 2 * p * gt - 2 * gi + p * math.pi
        folded = np.abs((exit_phi + math.pi) % (2 * math.pi) - math.pi)
        att = f_in if p == 0 else (1 - f_in) ** 2 * f_out ** (p - 1) * trans**p
        hist, _ = np.histogram(folded, bins=edges, weights=att * (2 / samples) / 2)
        out[p] = hist / (2 * width)  # both signs of phi share each folded bin
    return out


def n_table(size: int = 64, eta: float = 1.55, sigma_a: float = 0.3) -> F32:
    """[size][size][4]: row = cos theta_d in [0, 1], column = cos phi in [-1, 1] (texel centres)."""
    fine = 4 * size
    phi = (np.arange(fine) + 0.5) * math.pi / fine
    cos_phi = -1 + (np.arange(size) + 0.5) * 2 / size
    out = np.zeros((size, size, 4))
    for row in range(size):
        cd = (row + 0.5) / size
        lobes = n_lobes(phi, cd, eta, sigma_a)
        for k in range(3):
            out[row, :, k] = np.interp(np.arccos(cos_phi), phi, lobes[k])
    out[..., 3] = 1.0
    return out.astype(np.float32)
