"""shaker.analysis against synthetic data with a known answer."""
import numpy as np

from shaker.analysis import fit_relaxation


def test_relaxation_fit_recovers_a_known_exponential_with_honest_errors():
    # y = 2 + 5 exp(-t / 30) sampled once a unit over 200 units, Gaussian noise 0.05: over 200 draws the
    # pulls (tau - 30) / tau_err have mean ~0 and spread ~1, and the error covers the truth in most draws.
    rng = np.random.default_rng(11)
    t = np.arange(200.0)
    pulls = []
    for _ in range(200):
        y = 2 + 5 * np.exp(-t / 30) + rng.normal(0, 0.05, t.size)
        f = fit_relaxation(t, y, np.full(t.size, 0.05))
        assert f["ok"]
        pulls.append((f["tau"] - 30) / f["tau_err"])
        assert abs(f["y_inf"] - 2) < 5 * f["y_inf_err"]
    pulls = np.array(pulls)
    assert abs(pulls.mean()) < 0.25
    assert 0.8 < pulls.std() < 1.25
    assert np.mean(np.abs(pulls) < 2) > 0.9


def test_relaxation_fit_without_sigma_takes_its_error_from_the_scatter():
    rng = np.random.default_rng(5)
    t = np.arange(150.0)
    pulls = []
    for _ in range(100):
        f = fit_relaxation(t, 0.5 + 3 * np.exp(-t / 12) + rng.normal(0, 0.02, t.size))
        assert f["ok"]
        pulls.append((f["tau"] - 12) / f["tau_err"])
    assert 0.75 < np.std(pulls) < 1.3


def test_relaxation_fit_says_when_nothing_relaxes():
    # A flat series with a wiggle: whatever tau fits best, its amplitude and tau are not resolved.
    t = np.arange(50.0)
    f = fit_relaxation(t, np.full(t.size, 3.0) + 1e-3 * np.sin(t))
    assert not f["ok"]
