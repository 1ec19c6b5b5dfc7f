"""Bending filters: continuous prototypes, bilinear digital filters, named filters.

Pure filter mathematics (the layer before :mod:`lvctl.stability`). The filtered loops'
responses are :mod:`lvctl.stability.filtered`; the requirements of a filtered loop
:mod:`lvctl.signoff.requirements`; filter search and filter files :mod:`lvctl.design`.
"""

from lvctl._lazy import lazy_exports

_EXPORTS = {
    "DigitalAccuracy": "accuracy",
    "digital_accuracy": "accuracy",
    "DifferenceEquation": "digital",
    "bilinear": "digital",
    "difference_equation": "digital",
    "realise": "digital",
    "run_difference_equation": "digital",
    "run_second_order_sections": "digital",
    "second_order_sections": "digital",
    "SLEEPER_LAG_HZ": "named",
    "ryan_rate_gyro_filter": "named",
    "sleeper_lag_filter": "named",
    "biquad": "prototypes",
    "cascade": "prototypes",
    "lag_1": "prototypes",
    "lag_2": "prototypes",
    "lead_lag": "prototypes",
    "low_pass_1": "prototypes",
    "low_pass_2": "prototypes",
    "notch": "prototypes",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = [
    "SLEEPER_LAG_HZ",
    "DifferenceEquation",
    "DigitalAccuracy",
    "bilinear",
    "biquad",
    "cascade",
    "difference_equation",
    "digital_accuracy",
    "lag_1",
    "lag_2",
    "lead_lag",
    "low_pass_1",
    "low_pass_2",
    "notch",
    "realise",
    "run_difference_equation",
    "run_second_order_sections",
    "ryan_rate_gyro_filter",
    "second_order_sections",
    "sleeper_lag_filter",
]
