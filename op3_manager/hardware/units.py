"""Dynamixel units <-> SI, exactly as the XM430-W350 firmware counts them."""
import math

import numpy as np


class Units:
    """Conversions for one servo model (the ``units`` section of its device YAML)."""

    def __init__(self, device):
        u = device['units']
        self.rad_per_tick = float(u['rad_per_tick'])
        self.zero_tick = int(u['zero_tick'])
        self.rad_s_per_unit = float(u['velocity_unit_rpm']) * 2.0 * math.pi / 60.0
        self.amp_per_unit = float(u['current_unit_a'])

    def rad_to_ticks(self, rad):
        """Goal ticks of a position in rad (rounded to the nearest tick)."""
        return np.rint(np.asarray(rad) / self.rad_per_tick).astype(np.int64) + self.zero_tick

    def rad_to_tick(self, rad):
        """rad_to_ticks of one float, as a Python int (the controller's per-joint path; round()
        rounds half to even as np.rint does)."""
        return round(rad / self.rad_per_tick) + self.zero_tick

    def tick_to_rad(self, tick):
        """ticks_to_rad of one value, as a Python float."""
        return (float(tick) - self.zero_tick) * self.rad_per_tick

    def ticks_to_rad(self, ticks):
        return (np.asarray(ticks, dtype=float) - self.zero_tick) * self.rad_per_tick

    def rad_s_to_units(self, rad_s):
        return np.trunc(np.asarray(rad_s) / self.rad_s_per_unit).astype(np.int64)

    def units_to_rad_s(self, units):
        return np.asarray(units, dtype=float) * self.rad_s_per_unit

    def amps_to_units(self, amps):
        return np.trunc(np.asarray(amps) / self.amp_per_unit).astype(np.int64)

    def units_to_amps(self, units):
        return np.asarray(units, dtype=float) * self.amp_per_unit
