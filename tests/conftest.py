"""Shared test settings: hypothesis is derandomised so every run of the suite is the same run."""

from hypothesis import HealthCheck, settings

settings.register_profile("mvrank", derandomize=True, deadline=None, max_examples=60,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("mvrank")
