#!/usr/bin/env python3
"""Least-squares fits of the paper's figures (Chen, Liu & Li, Phys. Rev. E 94, 063108 (2016)),
each returning its parameters with 1-sigma standard errors:

  fit_penetration_drop  Fig. 3(b): N~* = 1 - (kappa_q / kappa_q,crit)^lambda
  fit_power_law         Fig. 4:    kappa_q,crit = A (1/P0*)^beta   (the paper: beta = -1.44)
  fit_capture_growth    Eq. (16), Fig. 9(a), Table III: eta = chi exp(-N_c / N_dep) + eta0
  binomial_sigma        the error bar of a capture efficiency eta measured with n test particles
                        (Sec. III B: 20 x 15 = 300 per measurement)

sigma given (in the data's units): weighted fit, errors from sigma alone (absolute_sigma=True).
sigma None: unweighted fit, errors scaled by the residuals (curve_fit's default).
Requires numpy and scipy (run with /usr/bin/python3).
"""
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from scipy.optimize import curve_fit


@dataclass
class Fit:
    """A fitted model: values and 1-sigma errors by name, chi2 (unit weights when unweighted), dof."""
    model: Callable
    values: dict
    errors: dict
    chi2: float
    dof: int
    weighted: bool
    fixed: dict = field(default_factory=dict)

    def curve(self, x):
        """The fitted model at x (array in, array out)."""
        return self.model(np.asarray(x, dtype=float), *self.values.values())

    def describe(self):
        """One line: 'kappa_crit = 0.112 ± 0.004, lambda = 3.1 ± 0.5 (chi2/dof = 1.1)'."""
        terms = [f"{name} = {self.values[name]:.4g} ± {self.errors[name]:.2g}" for name in self.values]
        terms += [f"{name} = {value:.4g} (fixed)" for name, value in self.fixed.items()]
        quality = (f"chi2/dof = {self.chi2 / self.dof:.2g}" if self.weighted
                   else f"rms residual = {np.sqrt(self.chi2 / self.dof):.2g}, unweighted")
        return ", ".join(terms) + f" ({quality})"


def _data(name, values):
    """values as a 1-D float array, all finite; else ValueError naming the argument."""
    array = np.atleast_1d(np.asarray(values, dtype=float))
    if array.ndim != 1:
        raise ValueError(f"{name} has shape {array.shape}; valid: a 1-D sequence of numbers")
    bad = np.flatnonzero(~np.isfinite(array))
    if bad.size:
        raise ValueError(f"{name}[{bad[0]}] = {array[bad[0]]}; valid: finite numbers")
    return array


def _require(name, array, valid, description):
    """ValueError naming the first element of array (or the scalar) where valid is False."""
    bad = np.flatnonzero(~np.atleast_1d(valid))
    if bad.size:
        label = name if np.ndim(array) == 0 else f"{name}[{bad[0]}]"
        raise ValueError(f"{label} = {np.atleast_1d(array)[bad[0]]}; valid: {description}")


def _checked(x_name, x, y_name, y, sigma, n_params):
    """x, y, sigma as arrays of one length, at least n_params + 1 points, sigma finite and > 0."""
    x, y = _data(x_name, x), _data(y_name, y)
    if x.size != y.size:
        raise ValueError(f"len({x_name}) = {x.size} but len({y_name}) = {y.size}; valid: equal lengths")
    if x.size < n_params + 1:
        raise ValueError(f"len({x_name}) = {x.size}; valid: at least {n_params + 1} points "
                         f"to fit {n_params} parameters")
    if sigma is not None:
        sigma = _data("sigma", sigma)
        if sigma.size not in (1, x.size):
            raise ValueError(f"len(sigma) = {sigma.size} but len({x_name}) = {x.size}; "
                             f"valid: one number or {x.size}")
        _require("sigma", sigma, sigma > 0, "numbers > 0")
        sigma = np.broadcast_to(sigma, x.shape)
    return x, y, sigma


def _fit(model, names, x, y, sigma, guess, bounds=(-np.inf, np.inf), fixed=None):
    """curve_fit of model(x, *params) to y, packed into a Fit."""
    values, covariance = curve_fit(model, x, y, p0=guess, sigma=sigma, absolute_sigma=sigma is not None,
                                   bounds=bounds)
    residuals = (y - model(x, *values)) / (1.0 if sigma is None else sigma)
    return Fit(model=model, values=dict(zip(names, values)),
               errors=dict(zip(names, np.sqrt(np.diag(covariance)))),
               chi2=float(residuals @ residuals), dof=x.size - len(names), weighted=sigma is not None,
               fixed=fixed or {})


def penetration_drop(kappa, kappa_crit, exponent):
    """Fig. 3(b): N~* = 1 - (kappa_q / kappa_q,crit)^lambda."""
    return 1.0 - (kappa / kappa_crit) ** exponent


def fit_penetration_drop(kappa, n_tilde, sigma=None, kappa_crit_guess=None):
    """Fig. 3(b): fit N~* = 1 - (kappa_q/kappa_q,crit)^lambda; kappa_crit > 0, lambda > 0."""
    kappa, n_tilde, sigma = _checked("kappa", kappa, "n_tilde", n_tilde, sigma, 2)
    _require("kappa", kappa, kappa >= 0, "numbers >= 0")
    guess = [kappa.max() if kappa_crit_guess is None else kappa_crit_guess, 2.0]
    if not guess[0] > 0:
        raise ValueError(f"kappa_crit_guess = {guess[0]}; valid: a number > 0 (or None: max(kappa))")
    return _fit(penetration_drop, ["kappa_crit", "lambda"], kappa, n_tilde, sigma, guess,
                bounds=([0.0, 0.0], [np.inf, np.inf]))


def power_law(x, prefactor, beta):
    """Fig. 4: kappa_q,crit = A (1/P0*)^beta."""
    return prefactor * x ** beta


def fit_power_law(x, y, sigma=None):
    """Fig. 4: fit kappa_q,crit = A (1/P0*)^beta in the linear domain (x, y > 0)."""
    x, y, sigma = _checked("x", x, "y", y, sigma, 2)
    _require("x", x, x > 0, "numbers > 0 (1/P0*)")
    _require("y", y, y > 0, "numbers > 0 (kappa_q,crit)")
    beta, log_prefactor = np.polyfit(np.log(x), np.log(y), 1)  # the starting point only
    return _fit(power_law, ["prefactor", "beta"], x, y, sigma, [np.exp(log_prefactor), beta])


def capture_growth(n_dep, chi, n_c, eta0):
    """Eq. (16): eta = chi exp(-N_c/N_dep) + eta0, taking its limit eta0 at N_dep = 0 (N_c > 0)."""
    growing = n_dep > 0
    return chi * np.where(growing, np.exp(-n_c / np.where(growing, n_dep, 1.0)), 0.0) + eta0


def fit_capture_growth(n_dep, eta, sigma=None, eta0=None):
    """Eq. (16): fit eta = chi exp(-N_c/N_dep) + eta0, eta0 held fixed when given (the paper: 0.123)."""
    if eta0 is not None and not np.isfinite(eta0):
        raise ValueError(f"eta0 = {eta0}; valid: a finite number (or None: fitted)")
    n_dep, eta, sigma = _checked("n_dep", n_dep, "eta", eta, sigma, 2 if eta0 is not None else 3)
    _require("n_dep", n_dep, n_dep >= 0, "numbers >= 0")
    start_eta0 = eta[np.argmin(n_dep)] if eta0 is None else eta0
    guess = [eta.max() - start_eta0, max(np.median(n_dep), 1.0)]
    if eta0 is None:
        return _fit(capture_growth, ["chi", "n_c", "eta0"], n_dep, eta, sigma, guess + [start_eta0],
                    bounds=([-np.inf, 0.0, -np.inf], np.inf))

    def with_eta0(n, chi, n_c):
        return capture_growth(n, chi, n_c, eta0)
    return _fit(with_eta0, ["chi", "n_c"], n_dep, eta, sigma, guess, bounds=([-np.inf, 0.0], np.inf),
                fixed={"eta0": eta0})


def binomial_sigma(eta, n):
    """Sec. III B: sqrt(eta (1 - eta) / n) for n test particles, eta clipped into [0.5/n, 1 - 0.5/n]."""
    eta, n = np.asarray(eta, dtype=float), np.asarray(n, dtype=float)
    _require("eta", eta, (eta >= 0) & (eta <= 1), "numbers in [0, 1]")
    _require("n", n, (n >= 1) & (n == np.round(n)), "integers >= 1")
    p = np.clip(eta, 0.5 / n, 1 - 0.5 / n)
    return np.sqrt(p * (1 - p) / n)
