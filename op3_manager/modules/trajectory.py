"""Smooth point-to-point profiles (pure functions of time, seconds)."""


def cubic_blend(t, duration):
    """s(t) in [0, 1] with zero velocity at both ends (third order); and ds/dt."""
    if duration <= 0.0 or t >= duration:
        return 1.0, 0.0
    if t <= 0.0:
        return 0.0, 0.0
    x = t / duration
    return 3 * x * x - 2 * x ** 3, (6 * x - 6 * x * x) / duration


def minimum_jerk(t, duration):
    """s(t) in [0, 1] with zero velocity and acceleration at both ends (fifth order); ds/dt."""
    if duration <= 0.0 or t >= duration:
        return 1.0, 0.0
    if t <= 0.0:
        return 0.0, 0.0
    x = t / duration
    return 10 * x ** 3 - 15 * x ** 4 + 6 * x ** 5, (30 * x ** 2 - 60 * x ** 3 + 30 * x ** 4) / duration
