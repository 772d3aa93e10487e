"""Marschner lobes and tables (fxlab.scene.marschner) against closed forms, no GL."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fxlab.scene.marschner import fresnel, lobe_shifts, m_lobe, m_table, n_lobes, n_table


def test_lobe_shifts_follow_the_r_lobe() -> None:
    (ar, att, atrt), (br, btt, btrt) = lobe_shifts(-8.0, 6.0)
    assert (ar, att, atrt) == pytest.approx(tuple(math.radians(x) for x in (-8.0, 4.0, 12.0)))
    assert (br, btt, btrt) == pytest.approx(tuple(math.radians(x) for x in (6.0, 3.0, 12.0)))


@pytest.mark.parametrize(("alpha", "beta"), [(-10.0, 5.0), (-5.0, 10.0), (-7.5, 7.5)])
def test_every_m_lobe_integrates_to_one(alpha: float, beta: float) -> None:
    th = np.linspace(-np.pi / 2, np.pi / 2, 40001)
    alphas, betas = lobe_shifts(alpha, beta)
    for a, b in zip(alphas, betas, strict=True):
        assert np.trapezoid(m_lobe(th, a, b), th) == pytest.approx(1.0, abs=1e-3)


def test_m_table_texels_hold_the_lobes_at_their_centres() -> None:
    tab = m_table(16, -7.5, 7.5)
    s = -1 + (np.arange(16) + 0.5) / 8
    i, j = 3, 11  # column sin theta_i, row sin theta_r
    th = (math.asin(s[i]) + math.asin(s[j])) / 2
    alphas, betas = lobe_shifts(-7.5, 7.5)
    assert tab[j, i, 0] == pytest.approx(float(m_lobe(np.array(th), alphas[0], betas[0])), rel=1e-6)
    assert tab[j, i, 3] == pytest.approx(math.cos((math.asin(s[j]) - math.asin(s[i])) / 2), rel=1e-6)


def test_fresnel_closed_forms() -> None:
    assert float(fresnel(1.55, np.array(1.0))) == pytest.approx(((1.55 - 1) / 2.55) ** 2)
    assert float(fresnel(1.55, np.array(0.0))) == pytest.approx(1.0)
    assert float(fresnel(1 / 1.55, np.array(0.2))) == 1.0  # total internal reflection


def test_n_r_spreads_exactly_the_reflected_energy_over_phi() -> None:
    fine = 512
    phi = (np.arange(fine) + 0.5) * math.pi / fine
    lobes = n_lobes(phi, 1.0, eta=1.55, sigma_a=0.0)
    h = np.linspace(-1, 1, 200001)
    reflected = np.trapezoid(fresnel(1.55, np.sqrt(1 - h * h)), h) / 2
    assert 2 * lobes[0].sum() * math.pi / fine == pytest.approx(reflected, rel=1e-3)
    absorbed = n_lobes(phi, 1.0, sigma_a=2.0)
    assert absorbed[1].sum() < 0.2 * lobes[1].sum()  # absorption dims the transmitted lobe
    tab = n_table(16)
    assert tab.shape == (16, 16, 4) and np.isfinite(tab).all() and tab[..., :3].min() >= 0
