"""Sampling plans, campaign runner and surrogate fitting; writes artifacts that `rom` loads."""
