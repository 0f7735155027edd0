"""The simulated hardware in a process of its own, so that physics and the manager overlap.

The one-cycle pipeline of the bus makes this exact, not an approximation: the physics of
cycle k runs with the goals written in cycle k-1, and what it samples is read only in cycle
k+1. So the hardware process simulates cycle k as soon as it has cycle k-1's writes, before
the manager's request for cycle k arrives: it answers that request at once and goes on with
cycle k+1 while the manager publishes and computes cycle k+1's goals. A cycle of the pair
costs the longer of the two sides' work, not their sum; what the manager reads is, to the
bit, what the same hardware in the manager's process gives (test_hardware.py checks it).
Forwarded world calls (a push) act from the first cycle not yet simulated: one cycle later
than in the manager's process.

``HardwareProcess`` implements hardware/interface.py's contract: a ``bus`` with bulk_read,
sync_write, write, write_bytes, cycle, tables, write_errors and stats; ``units``; a ``world``
whose imu() and ground_truth() are the last replies' and whose other calls (reset, pushes) are
synchronous requests. Inputs and outputs are plain Python data, pickled over a pipe.
"""
import multiprocessing as mp
import os
import time
from multiprocessing.reduction import ForkingPickler

import numpy as np

from op3_manager.hardware.bus import BulkRead, BusStats
from op3_manager.hardware.ground_truth import GroundTruth, unpack_truth_sample
from op3_manager.hardware.interface import HardwareInterface, SimulatedWorld
from op3_manager.hardware.control_table import ControlTable, ControlTableLayout
from op3_manager.hardware.device import load_device
from op3_manager.hardware.units import Units


IMU_KEYS = ('orientation', 'gyro', 'acc')   # the IMU's readings, in the order the replies carry them
MANAGER_SLOWER = 1e-4   # s: a request waited for longer than this came from the slower side

# the world calls a request may name (hardware/interface.py's SimulatedWorld, less the replies' own)
WORLD_CALLS = ('reset', 'apply_body_wrench', 'push', 'wrench_in_world', 'base_com_in_link', 'torso_pose')


def _renice(increment):
    """This process's niceness raised (or, where permitted, lowered) by ``increment``: (asked,
    had) niceness. Lowering it needs the privilege (root, CAP_SYS_NICE, RLIMIT_NICE); without it
    the process keeps the niceness it had."""
    before = os.nice(0)
    try:
        return before + increment, os.nice(increment)
    except PermissionError:
        return before + increment, before


def _serve(conn, model_config, hw_cfg, backend, initial_q):
    import signal
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the manager decides when this process ends
    # the simulator stands in for servos that on the robot compute on their own: in real time it
    # must not take the CPU from the manager's loop when that wakes up at its deadline; in
    # lockstep it sets the pace (the node's choice of ``nice``)
    niceness = _renice(int(hw_cfg.get('process', {}).get('nice', 0)))
    from op3_manager.hardware.local import build_hardware  # the firmware: only this process needs it
    from op3_manager.robot.model import RobotModel
    model = RobotModel.load(model_config)
    hw = build_hardware(model, hw_cfg, backend=backend, initial_q=initial_q, gui=hw_cfg['world'].get('gui', False))
    bus, world = hw.bus, hw.world

    def reply():
        read = bus.bulk_read()
        errors, bus.write_errors = list(bus.write_errors), []
        imu = world.imu()
        return {'read': (read.rows, read.lost, read.errors), 'write_errors': errors, 'stats': vars(bus.stats).copy(),
                'imu': tuple(imu[key].tolist() for key in IMU_KEYS),   # lists pickle faster than arrays
                'truth': world.packed_truth_sample(),   # a GroundTruth instead when there is time (below)
                'physics': world.cycle_physics_seconds}

    def message(out):
        return ForkingPickler.dumps(('cycle', out))

    def simulate(period):
        """One cycle and its reply, with the seconds this process spent on them."""
        start = time.perf_counter()
        bus.cycle_queued(period)
        out = reply()
        out['compute'] = time.perf_counter() - start
        return out

    def prepared(out):
        """The reply's message made before the manager asks for it, when the manager is the
        slower side (its last request came after this process had waited for it more than
        ``MANAGER_SLOWER`` s): the GroundTruth is then made here, and the message pickled, off
        the manager's path. Else (the simulation is the slower side) the TruthSample goes packed
        and the manager makes the GroundTruth (ProcessWorld.ground_truth): the same values either
        way. The last wait decides, not a poll of the pipe: a poll costs 20 us here, once the
        simulation has evicted it from the caches."""
        out['truth'] = world.truth_model.truth(unpack_truth_sample(out['truth']))
        return message(out)

    ready = reply()
    conn.send(('ready', dict(ready, truth_model=world.truth_model, niceness=niceness,
                             read_layout=(tuple(bus.names), tuple(bus.read_items)))))
    ahead = None  # the reply of the cycle simulated before its request arrived
    ahead_message = None  # and its message, if it was made before the request came
    manager_slower = False
    while True:
        waiting = time.perf_counter()
        kind, payload = conn.recv()
        if kind == 'cycle':
            manager_slower = time.perf_counter() - waiting > MANAGER_SLOWER
            writes, period = payload
            if ahead is None:  # the first cycle: it runs with no writes
                ahead = simulate(period)
            conn.send_bytes(ahead_message or message(ahead))
            for method, args in writes:  # this cycle's writes, delivered at the start of the next
                getattr(bus, method)(*args)
            ahead = simulate(period)
            ahead_message = prepared(ahead) if manager_slower else None
        elif kind == 'call':
            name, args, kwargs = payload
            try:
                if name not in WORLD_CALLS:
                    raise AttributeError('the hardware process serves %s, not %r' % (', '.join(WORLD_CALLS), name))
                conn.send(('call', (True, getattr(world, name)(*args, **kwargs))))
            except Exception as exc:  # sent back to the caller, raised there
                conn.send(('call', (False, exc)))
        elif kind == 'close':
            hw.close()
            conn.send(('closed', None))
            return


class ProcessBus:
    """The manager-side bus: writes are queued locally and shipped with the cycle request."""

    def __init__(self, owner, tables):
        self._owner = owner
        self.tables = tables
        self._writes = []
        self.write_errors = []
        self.stats = BusStats()

    def sync_write(self, item, values):
        self._writes.append(('sync_write', (item, dict(values))))

    def write(self, joint, item, value):
        self._writes.append(('write', (joint, item, int(value))))

    def write_bytes(self, joint, start_item, data):
        self._writes.append(('write_bytes', (joint, start_item, bytes(data))))

    def bulk_read(self):
        rows, lost, errors = self._owner.latest()['read']
        names, items = self._owner.read_layout   # the bulk read's joints and items
        return BulkRead(names, items, rows, lost, errors)

    def cycle(self, period):
        writes, self._writes = self._writes, []
        self._owner.start_cycle(writes, period)


class ProcessWorld(SimulatedWorld):
    """The manager-side world: the latest IMU and ground truth; the other calls are requests
    to the world in the hardware process (they act from the first cycle not yet simulated)."""

    def __init__(self, owner):
        self._owner = owner
        self._truth = (None, None)   # (the packed TruthSample, its GroundTruth) last made
        self._imu = (None, None)     # (the IMU's readings as sent, as arrays) last made

    def imu(self):
        """The IMU's readings of the last reply ({orientation, gyro, acc}: arrays, made once a reply)."""
        readings = self._owner.latest()['imu']
        if self._imu[0] is not readings:
            self._imu = (readings, {key: np.array(values) for key, values in zip(IMU_KEYS, readings)})
        return self._imu[1]

    def ground_truth(self):
        """The ground truth of the last finished cycle (the state at this cycle's start, the
        instant the bulk read sampled); never waits for the cycle in flight. Made here from the
        process's packed TruthSample, once per cycle."""
        sample = self._owner.finished()['truth']
        if isinstance(sample, GroundTruth):   # made in the process, while it waited for the manager
            return sample
        if self._truth[0] is not sample:
            self._truth = (sample, self._owner.truth_model.truth(unpack_truth_sample(sample)))
        return self._truth[1]

    def reset(self, q):
        return self._owner.call('reset', (q,), {})

    def apply_body_wrench(self, link, reference_frame, point, force, torque, delay, duration):
        return self._owner.call('apply_body_wrench', (link, reference_frame, point, force, torque, delay, duration),
                                {})

    def push(self, force, duration):
        return self._owner.call('push', (force, duration), {})

    def wrench_in_world(self, wrench):
        return self._owner.call('wrench_in_world', (wrench,), {})

    def base_com_in_link(self):
        return self._owner.call('base_com_in_link', (), {})

    def torso_pose(self):
        return self._owner.call('torso_pose', (), {})


class HardwareProcess(HardwareInterface):
    """The manager's side of the hardware process. ``wait`` False: the constructor returns as
    soon as the process is started, so that the caller builds its own part (the modules: 1 s)
    while the process imports and loads the robot (2 s); ``wait_ready()`` (or the first use of
    the bus or the world) then waits for the process's first reply."""

    def __init__(self, model, hw_cfg, backend='pybullet', initial_q=None, wait=True):
        device = load_device(hw_cfg['servo'])
        layout = ControlTableLayout(device['control_table'])
        # tables with the layout only, for the controller's validation of raw writes
        tables = {j.name: ControlTable(layout, {'ID': j.dxl_id}) for j in model.joints}
        ctx = mp.get_context('spawn')
        self._conn, child = ctx.Pipe()
        self._proc = ctx.Process(target=_serve, args=(child, model.config, hw_cfg, backend, initial_q), daemon=True)
        self._proc.start()
        self._pending = False
        self._latest = None          # the last reply; None until the process's first ('ready')
        self.read_layout = None      # (joint names, items) of the process's bulk read
        self.niceness = None         # (asked, had): the process's niceness (``process.nice``)
        self.truth_model = None      # what makes a GroundTruth of the process's packed samples
        self.bus = ProcessBus(self, tables)
        self.units = Units(device)
        self.world = ProcessWorld(self)
        if wait:
            self.wait_ready()

    def wait_ready(self):
        """Wait for the process's first reply (it has loaded the robot); raises if it died."""
        if self._latest is not None:
            return
        try:
            kind, ready = self._conn.recv()
        except EOFError:
            kind, ready = None, None
        if kind != 'ready':
            raise RuntimeError('the hardware process did not start')
        self.read_layout = ready.pop('read_layout')
        self.truth_model = ready.pop('truth_model')
        self.niceness = ready.pop('niceness')
        self._latest = ready

    def start_cycle(self, writes, period):
        self.latest()  # one cycle in flight at a time
        self._conn.send(('cycle', (writes, period)))
        self._pending = True

    def compute_time(self):
        """Seconds the hardware process spent simulating the last cycle received (physics,
        firmware, bus and the reply), or None before the first."""
        return self.finished().get('compute')

    def physics_time(self):
        return self.finished().get('physics')

    def finished(self):
        """The reply of the last cycle already received (no wait, but for the first reply)."""
        self.wait_ready()
        return self._latest

    def latest(self):
        """The reply of the last cycle (waits for it if the cycle is still running)."""
        self.wait_ready()
        if self._pending:
            _, self._latest = self._conn.recv()
            self._pending = False
            self.bus.write_errors.extend(self._latest['write_errors'])
            self._latest['write_errors'] = []
            for key, value in self._latest['stats'].items():
                setattr(self.bus.stats, key, value)
        return self._latest

    def call(self, name, args, kwargs):
        self.latest()
        self._conn.send(('call', (name, args, kwargs)))
        _, (ok, value) = self._conn.recv()
        if not ok:
            raise value
        return value

    def close(self):
        if self._proc.is_alive():
            try:
                self.latest()
                self._conn.send(('close', None))
                self._conn.recv()
            except (EOFError, OSError):
                pass
            self._proc.join(5.0)
        if self._proc.is_alive():
            self._proc.terminate()
