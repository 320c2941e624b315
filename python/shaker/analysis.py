"""Fits shaker's scripts apply to what a run wrote; numpy only."""
import math

import numpy as np


def fit_relaxation(t, y, sigma=None):
    """y = y_inf + (y_0 - y_inf) exp(-t / tau), weighted by 1/sigma^2 (unweighted without sigma).

    Variable projection: for each tau the two linear parameters follow by weighted least squares, and tau
    minimises chi^2 by golden-section search on log tau between the sampling interval and 100 times the span.
    Errors come from the Jacobian at the optimum, scaled by chi^2_red when it exceeds 1 (always, without
    sigma: the residuals' scatter is then the error). Returns a dict with
    tau, tau_err, y_inf, y_inf_err, y_0, chi2_red and ok: False when no relaxation is resolved in this span
    (the minimum at a bound of the search, tau uncertain by half itself, or an amplitude within 3 errors of
    zero)."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    w = np.ones_like(y) if sigma is None else 1 / np.maximum(np.asarray(sigma, float), 1e-300) ** 2
    t = t - t[0]

    def linear(tau):
        e = np.exp(-t / tau)
        A = np.stack([np.ones_like(t), e], axis=1) * np.sqrt(w)[:, None]
        coef, *_ = np.linalg.lstsq(A, y * np.sqrt(w), rcond=None)
        r = y - coef[0] - coef[1] * e
        return float(np.sum(w * r * r)), coef

    step = np.min(np.diff(t)) if len(t) > 1 else 1.0
    lo, hi = math.log(step), math.log(100 * max(t[-1], step))
    g = (math.sqrt(5) - 1) / 2
    a, b = lo, hi
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = linear(math.exp(c))[0], linear(math.exp(d))[0]
    for _ in range(200):
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = linear(math.exp(c))[0]
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = linear(math.exp(d))[0]
        if b - a < 1e-10:
            break
    tau = math.exp(0.5 * (a + b))
    chi2, (y_inf, amp) = linear(tau)
    dof = max(1, len(t) - 3)
    chi2_red = chi2 / dof
    e = np.exp(-t / tau)
    J = np.stack([np.ones_like(t), e, amp * t / tau ** 2 * e], axis=1)
    # Without sigma the scatter is the only error there is: the covariance takes chi^2_red whatever it is.
    cov = np.linalg.pinv(J.T @ (J * w[:, None])) * (chi2_red if sigma is None else max(1.0, chi2_red))
    at_bound = (0.5 * (a + b) - lo) < 1e-6 or (hi - 0.5 * (a + b)) < 1e-6
    tau_err, amp_err = math.sqrt(max(cov[2, 2], 0)), math.sqrt(max(cov[1, 1], 0))
    resolved = not at_bound and tau_err < 0.5 * tau and abs(amp) > 3 * amp_err
    return {"tau": tau, "tau_err": tau_err, "y_inf": float(y_inf), "y_inf_err": math.sqrt(max(cov[0, 0], 0)),
            "y_0": float(y_inf + amp), "chi2_red": chi2_red, "ok": resolved}
