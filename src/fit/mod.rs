//! Fitting toolkit: readings, least-squares problems with argmin, uncertainties, comparison.
