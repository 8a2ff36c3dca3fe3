#!/usr/bin/env python3
"""fits.py recovers known parameters from synthetic data, and its errors are honest; and the
clogging criterion applied afterwards to a series (kappa_series.clogs_within) and the deposit's
losses (structures.deposit_losses), each on a synthetic one.

For each fit: the paper's parameters, Gaussian noise of a known sigma (fixed seeds), a fit with that
sigma; then one realization lies within 3 sigma of the truth, the pulls (fitted - true)/error over
300 realizations have sd ~ 1 and mean ~ 0, and bad input raises ValueError naming the argument.
The noise is kept small enough (errors of a few per cent on each parameter) for the linear error
propagation of the nonlinear fits to hold. One line per check; exit code 1 on any failure.
Run: /usr/bin/python3 examples/10_paper/fits_test.py  (needs numpy and scipy; ~ seconds)
"""
import re
import sys
import time
import warnings

import numpy as np

import fits

REALIZATIONS = 300
failures = []


def check(name, ok, detail):
    print(f"{'PASS' if ok else 'FAIL'}  {name}: {detail}")
    if not ok:
        failures.append(name)


kappa = np.linspace(0.0, 0.1, 7)                 # Fig. 3(b): kappa_q up to just below kappa_q,crit
inverse_p0 = np.array([0.2, 0.35, 0.6, 1.0])     # Fig. 4: 1/P0* over a factor of 5
n_dep = np.arange(0.0, 801.0, 100.0)             # Fig. 9(a): N_dep = 0, 100, ..., 800
fig4_truth = {"prefactor": 0.03, "beta": -1.44}  # kappa_crit = 0.03..0.30
fig4_sigma = 0.02 * fits.power_law(inverse_p0, *fig4_truth.values())  # 2 % relative, per point

# name, fit(x, y, sigma), x, true parameters, the true curve, sigma of the noise
CASES = [
    ("Fig. 3(b) penetration drop", fits.fit_penetration_drop, kappa,
     {"kappa_crit": 0.107, "lambda": 3.0}, fits.penetration_drop(kappa, 0.107, 3.0), 0.01),
    ("Fig. 4 power law", fits.fit_power_law, inverse_p0,
     fig4_truth, fits.power_law(inverse_p0, *fig4_truth.values()), fig4_sigma),
    ("Eq. 16, eta0 = 0.123 fixed", lambda x, y, s: fits.fit_capture_growth(x, y, s, eta0=0.123), n_dep,
     {"chi": 1.17, "n_c": 212.0}, fits.capture_growth(n_dep, 1.17, 212.0, 0.123), 0.01),
    ("Eq. 16, eta0 fitted", fits.fit_capture_growth, n_dep,
     {"chi": 1.17, "n_c": 212.0, "eta0": 0.123}, fits.capture_growth(n_dep, 1.17, 212.0, 0.123), 0.01),
]

start = time.perf_counter()
for seed, (name, fit, x, truth, y_true, sigma) in enumerate(CASES, start=2016):
    rng = np.random.default_rng(seed)
    one = fit(x, y_true + rng.normal(0.0, sigma, x.size), sigma)
    # 3 sigma: a Gaussian pull exceeds 3 with probability 0.003 (per parameter; the seed is fixed)
    pulls = {key: (one.values[key] - truth[key]) / one.errors[key] for key in truth}
    check(f"{name}: one realization within 3 sigma", all(abs(p) < 3 for p in pulls.values()),
          f"{one.describe()}; pulls " + ", ".join(f"{k} {p:+.2f}" for k, p in pulls.items()))

    samples = {key: [] for key in truth}
    for _ in range(REALIZATIONS):
        result = fit(x, y_true + rng.normal(0.0, sigma, x.size), sigma)
        for key in truth:
            samples[key].append((result.values[key] - truth[key]) / result.errors[key])
    for key, values in samples.items():
        sd, mean = np.std(values, ddof=1), np.mean(values)
        # sd in [0.8, 1.25]: the sample sd of 300 unit Gaussians scatters by 1/sqrt(600) = 0.04, so
        # this is > 5 of those either side; outside it the reported error is wrong by > 20 %.
        # |mean| < 0.25: the sample mean scatters by 1/sqrt(300) = 0.058, so 4.3 of those; outside it
        # the fit is biased by more than a quarter of its error.
        check(f"{name}: pulls of {key} over {REALIZATIONS}", 0.8 <= sd <= 1.25 and abs(mean) < 0.25,
              f"sd {sd:.3f} (valid 0.8..1.25), mean {mean:+.3f} (valid +-0.25)")

# sigma None: the same values as with a uniform sigma, errors scaled by the residuals (curve_fit's
# default): error_unweighted = error_absolute * sqrt(chi2/dof). Equal to 1e-6 relative: the same
# minimization, only the stopping point of the iteration differs.
noisy = CASES[0][4] + np.random.default_rng(7).normal(0.0, 0.01, kappa.size)
weighted, unweighted = fits.fit_penetration_drop(kappa, noisy, 0.01), fits.fit_penetration_drop(kappa, noisy)
scale = np.sqrt(weighted.chi2 / weighted.dof)
check("sigma None: values as with uniform sigma, errors scaled by sqrt(chi2/dof)",
      all(np.isclose(unweighted.values[k], weighted.values[k], rtol=1e-6)
          and np.isclose(unweighted.errors[k], weighted.errors[k] * scale, rtol=1e-6) for k in weighted.values),
      unweighted.describe())

# N_dep = 0: the model's limit eta0, exactly, with no divide-by-zero warning (warnings are errors here)
with warnings.catch_warnings():
    warnings.simplefilter("error")
    at_zero = fits.fit_capture_growth(n_dep, CASES[2][4], 0.01, eta0=0.123).curve(np.array([0.0, 100.0]))
check("Eq. 16 at N_dep = 0: eta0, no warning", at_zero[0] == 0.123 and at_zero[1] > 0.123,
      f"curve(0, 100) = {at_zero}")

# binomial_sigma: sqrt(eta (1 - eta) / n), eta = 0 or 1 floored at half a particle (p = 0.5/n); exact
# to 1e-12 relative (rounding only)
n = 300
expected = np.sqrt([0.25 / n, (0.5 / n) * (1 - 0.5 / n) / n, (0.5 / n) * (1 - 0.5 / n) / n, 0.1 * 0.9 / n])
got = fits.binomial_sigma([0.5, 0.0, 1.0, 0.1], n)
check("binomial_sigma: sqrt(eta(1-eta)/n), floored at half a particle", np.allclose(got, expected, rtol=1e-12),
      f"eta 0.5, 0, 1, 0.1 with n = {n}: {np.round(got, 5)}")

# bad input: ValueError whose message names the argument (as a whole word)
BAD = [
    ("mismatched lengths", "n_tilde", lambda: fits.fit_penetration_drop(kappa, np.ones(6))),
    ("too few points", "x", lambda: fits.fit_power_law([0.2, 0.4], [0.3, 0.1])),
    ("too few points, eta0 fitted", "n_dep", lambda: fits.fit_capture_growth([0, 100, 200], [0.1, 0.2, 0.3])),
    ("non-finite value", "eta", lambda: fits.fit_capture_growth(n_dep, np.r_[np.nan, np.ones(8)])),
    ("non-positive sigma", "sigma", lambda: fits.fit_power_law(inverse_p0, np.ones(4), sigma=[0.1, 0.1, 0, 0.1])),
    ("sigma of the wrong length", "sigma", lambda: fits.fit_power_law(inverse_p0, np.ones(4), sigma=[0.1, 0.1])),
    ("negative N_dep", "n_dep", lambda: fits.fit_capture_growth(n_dep - 100, np.ones(9), eta0=0.123)),
    ("non-positive 1/P0*", "x", lambda: fits.fit_power_law([0, 1, 2, 3], np.ones(4))),
    ("negative kappa", "kappa", lambda: fits.fit_penetration_drop(-kappa, np.ones(7))),
    ("eta outside [0, 1]", "eta", lambda: fits.binomial_sigma(1.2, 300)),
    ("n of zero particles", "n", lambda: fits.binomial_sigma(0.5, 0)),
]
for what, argument, call in BAD:
    try:
        call()
        check(f"bad input, {what}", False, "no ValueError raised")
    except ValueError as error:
        check(f"bad input, {what}", re.search(rf"\b{argument}\b", str(error)) is not None,
              f"ValueError: {error}")

# The clogging criterion judged afterwards on a series (kappa_series.clogs_within): rows 0.5 t~
# apart, passages at t~ = 1, 2, 3 and none to the end at 15.5; the span without a passage is
# counted from the last row before the last passage (2.5): 13 t~. A series without any passage
# never clogs.
import kappa_series  # noqa: E402  (after the fits' checks: it imports the campaign engine)
times = np.arange(0.0, 16.0, 0.5)
passed = np.searchsorted([1.0, 2.0, 3.0], times, side="right")  # N* after each passage
series = [{"time_tilde": t, "passed_constriction": n} for t, n in zip(times, passed)]
for window, expected in ((10.0, True), (13.0, True), (13.5, False)):
    check(f"clogging window {window:g} t~ afterwards on a series", kappa_series.clogs_within(series, window) == expected,
          f"N* constant after the row at t~ = 2.5 until 15.5: expected {expected}")
check("no clog without a passage", not kappa_series.clogs_within([dict(r, passed_constriction=0) for r in series], 1.0),
      "N* = 0 for 15.5 t~")

# The deposit's losses along a series (structures.deposit_losses): a count that grows to 500,
# falls to 150 over three rows, regrows to 700 with a dip of 60 (not a loss: <= 100), and falls
# again to 400; the second loss is measured from the regrown peak.
import structures  # noqa: E402
counts = [0, 200, 500, 400, 250, 150, 300, 640, 580, 700, 650, 400]
losses = structures.deposit_losses([0.5 * i for i in range(len(counts))], counts)
check("deposit losses along a series", losses == [(1.0, 500, 2.5, 150), (4.5, 700, 5.5, 400)],
      f"{losses}: expected 500 at 1.0 -> 150 at 2.5 and 700 at 4.5 -> 400 at 5.5")

print(f"{len(failures)} of the checks failed" if failures else "all checks passed",
      f"({time.perf_counter() - start:.1f} s)")
sys.exit(1 if failures else 0)
