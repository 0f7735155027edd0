"""How late this machine wakes an idle loop that sleeps to absolute deadlines (seconds).

The floor under any real-time figure of the manager: on a virtual machine whose vCPU is
sometimes descheduled for tens of milliseconds, no loop can do better than this.
"""
import time

import numpy as np


def idle_loop_lateness(period=0.008, cycles=625, spin=0.0003, clock=time.monotonic):
    """Lateness (s) of each wake-up of an empty loop with the manager's clock policy."""
    late = np.empty(cycles)
    deadline = clock() + period
    for k in range(cycles):
        remaining = deadline - clock()
        if remaining > spin:
            time.sleep(remaining - spin)
        while clock() < deadline:
            pass
        now = clock()
        late[k] = now - deadline
        deadline = now + 0.003 if late[k] > 0.0001 else deadline + period
    return late
