"""A Dynamixel protocol 2.0 bus at 2 Mbps between the manager and the simulated servos.

The one-cycle pipeline of the ROBOTIS controller: ``bulk_read()`` in cycle k returns what the
servos answered at the end of cycle k-1; writes queued in cycle k (``sync_write``, ``write``,
``write_bytes``) reach the servos' control tables at the start of cycle k+1. ``cycle()`` runs
the servos for one control period between the two. The bus time of a cycle is computed from
the packet sizes. Faults: lost status packets (the reader keeps the last value and counts the
loss), servos that never answer, servos that report an overload.
"""
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np


@dataclass
class BulkRead:
    """One bulk read as the manager receives it: raw values per item and joint. ``rows[k][i]`` is
    item ``items[k]`` of joint ``names[i]`` (a lost joint's last value that arrived); the rows are
    the bus's, made new by each sample: a reader must not change them."""
    names: tuple
    items: tuple
    rows: list
    lost: list = field(default_factory=list)   # joints whose status packet did not arrive
    errors: dict = field(default_factory=dict)  # joint -> hardware_error_status, where non-zero

    @cached_property
    def values(self):
        """{joint: {item: raw value}}, the same values by joint (made when first asked)."""
        return {name: dict(zip(self.items, answer)) for name, answer in zip(self.names, zip(*self.rows))}


@dataclass
class BusStats:
    cycles: int = 0
    lost_packets: int = 0
    refused_writes: int = 0
    last_cycle_bus_time: float = 0.0
    losses_by_joint: dict = field(default_factory=dict)


class DynamixelBus:
    """The bus over ``servos`` (a SimulatedServos); ``bus_cfg`` is config hardware.bus."""

    def __init__(self, servos, bus_cfg):
        self.servos = servos
        self.tables = servos.tables
        self.names = list(servos.model.joint_names)
        self.cfg = bus_cfg
        self.read_items = list(bus_cfg['read_items'])
        self._read_columns = [servos.table_bank.column(item) for item in self.read_items]  # unknown items fail here
        self._errors = servos.table_bank.column('hardware_error_status')
        self._return_delays = servos.table_bank.column('return_delay_time')
        self._bus_time = (None, 0.0)   # (the last cycle's packet shapes and return delays, its bus time)
        faults = bus_cfg.get('faults', {}) or {}
        self.loss_probability = float(faults.get('read_loss_probability', 0.0))
        self.silent = set(faults.get('silent_joints', []) or [])
        self.rng = np.random.default_rng(int(faults.get('seed', 0)))
        overload_bit = 1 << int(servos.device['error_bits']['overload'])
        for name in faults.get('overloaded_joints', []) or []:
            servos.bank.set_error(self.names.index(name), overload_bit)
        self._pending = []    # writes queued this cycle
        self._in_flight = []  # writes queued last cycle, delivered at the start of this one
        self._names, self._items = tuple(self.names), tuple(self.read_items)
        self._last = [[self.tables[n].get(item) for n in self.names] for item in self.read_items]  # rows, as BulkRead
        self._lost_now = []
        self.stats = BusStats()
        self.write_errors = []  # (joint, item, reason) of refused writes, drained by the manager

    # ----------------------------------------------------------------- manager side
    def bulk_read(self):
        """The answer to the bulk read requested last cycle."""
        errors = {}
        if np.count_nonzero(self._errors):   # (a tenth of .any()'s cost on a column view)
            errors = {self.names[i]: int(self._errors[i]) for i in self._errors.nonzero()[0]
                      if self.names[i] not in self._lost_now}
        return BulkRead(self._names, self._items, self._last, list(self._lost_now), errors)

    def sync_write(self, item, values):
        """Queue one item for several joints (raw units), sent as one sync-write packet."""
        self._pending.append(('sync', item, dict(values)))

    def write(self, joint, item, value):
        """Queue a single-item write to one joint."""
        self._pending.append(('sync', item, {joint: int(value)}))

    def write_bytes(self, joint, start_item, data):
        """Queue a raw control-table write (WriteControlTable)."""
        self._pending.append(('bytes', start_item, {joint: bytes(data)}))

    # ----------------------------------------------------------------- the bus itself
    def cycle(self, period):
        """Deliver last cycle's writes, run the servos for one period, sample the answers."""
        delivered, self._in_flight, self._pending = self._in_flight, self._pending, []
        self._run(period, delivered)

    def cycle_queued(self, period):
        """The same cycle when the writes queued so far are already last cycle's: the hardware
        process (process.py) simulates each cycle before the manager's request for it arrives,
        so a cycle's writes reach it only after that cycle, at the start of the next one."""
        delivered, self._pending = self._pending, []
        self._run(period, delivered)

    def _run(self, period, delivered):
        self._deliver(delivered)
        self.stats.last_cycle_bus_time = self.cycle_bus_time(delivered)
        self.servos.run_cycle(period)
        self._sample()
        self.stats.cycles += 1

    def _deliver(self, packets):
        for kind, item, per_joint in packets:
            if self.silent:
                per_joint = {joint: value for joint, value in per_joint.items() if joint not in self.silent}
            write = self.servos.raw_write if kind == 'bytes' else self.servos.sync_write
            refused = write(item, per_joint)
            for joint, reason in refused:
                self.stats.refused_writes += 1
                self.write_errors.append((joint, item, reason))

    def _sample(self):
        """The status packets of this cycle: each servo's read items, or, for a packet lost (a
        silent servo, or a loss drawn in the joints' order), its last values that arrived."""
        self._lost_now = []
        rows = [column.tolist() for column in self._read_columns]
        if self.silent or self.loss_probability > 0.0:
            for i, name in enumerate(self.names):
                if name in self.silent or (self.loss_probability > 0.0 and self.rng.random() < self.loss_probability):
                    self._lost_now.append(name)
                    self.stats.lost_packets += 1
                    self.stats.losses_by_joint[name] = self.stats.losses_by_joint.get(name, 0) + 1
                    for row, last in zip(rows, self._last):
                        row[i] = last[i]
        self._last = rows

    # ----------------------------------------------------------------- bus-time model
    def _packet_time(self, n_bytes):
        return n_bytes * self.cfg['bits_per_byte'] / float(self.cfg['baudrate'])

    def cycle_bus_time(self, packets=None):
        """Seconds of bus traffic in one cycle: the writes sent, the bulk-read request, the
        status packets of every servo that answers (after its return delay) and the OpenCR's."""
        if packets is None:
            packets = [('sync', 'goal_position', {n: 0 for n in self.names})]
        shape = (tuple((kind, item, len(per_joint), len(next(iter(per_joint.values()))) if kind == 'bytes' else 0)
                       for kind, item, per_joint in packets), self._return_delays.tobytes())
        if shape != self._bus_time[0]:
            self._bus_time = (shape, self._bus_time_of(shape[0]))
        return self._bus_time[1]

    def _bus_time_of(self, packets):
        """cycle_bus_time of packets as (kind, item, joints, bytes of a raw write)."""
        layout = next(iter(self.tables.values())).layout
        overhead, status_overhead = self.cfg['packet_overhead'], self.cfg['status_overhead']
        total = 0
        for kind, item, joints, raw_size in packets:
            size = raw_size if kind == 'bytes' else layout.item(item).size
            total += overhead + 4 + joints * (1 + size)
        read_bytes = sum(layout.item(i).size for i in self.read_items)
        devices = len(self.names) + 1  # the servos and the OpenCR
        total += overhead + 5 * devices
        answering = [n for n in self.names if n not in self.silent]
        total += len(answering) * (status_overhead + read_bytes) + self.cfg['opencr_status_bytes']
        delays = self._return_delays.tolist()
        delay = sum(delays[i] for i, n in enumerate(self.names) if n not in self.silent) * self.cfg['return_delay_unit']
        return self._packet_time(total) + delay
