"""A Dynamixel control table: typed items over a byte memory, as the servo's firmware keeps it.

Values are raw Dynamixel units (ticks, 0.229 rpm, 2.69 mA, gain units); little-endian, signed
items in two's complement. EEPROM items refuse writes while torque is enabled, as on the servo.
"""
import struct
from dataclasses import dataclass, field

import numpy as np

from op3_manager.errors import ControlTableError  # noqa: F401  (raised here: an access the table refuses)

@dataclass(frozen=True)
class Item:
    name: str
    address: int
    size: int
    access: str
    memory: str
    minimum: int
    maximum: int
    default: int
    codec: struct.Struct = field(init=False, repr=False, compare=False)

    signed: bool = field(init=False, repr=False, compare=False)
    writable: bool = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, 'signed', self.minimum < 0)
        object.__setattr__(self, 'writable', 'W' in self.access)
        object.__setattr__(self, 'codec', struct.Struct('<' + self.format_char))

    @property
    def format_char(self):
        """The item's struct format character (little-endian, its size and sign)."""
        fmt = {1: 'b', 2: 'h', 4: 'i'}[self.size]
        return fmt if self.signed else fmt.upper()


class TableBank:
    """The control tables of several servos of one layout in one memory: row i of ``memory``
    ((servos, layout size) bytes) is servo i's table, and ``column(name)`` is an item over every
    servo as a typed array that reads and writes that memory. This is the firmware's and the
    bus's per-cycle path (20 servos x 4 items every 8 ms, one numpy operation an item); the
    tables, ``tables[name]``, are the same bytes seen one servo at a time."""

    def __init__(self, layout, names, overrides):
        self.layout = layout
        self.names = list(names)
        self.index = {name: i for i, name in enumerate(self.names)}
        self.memory = np.zeros((len(self.names), layout.size), dtype=np.uint8)
        self.tables = {name: ControlTable(layout, overrides.get(name), memory=self.memory[i])
                       for i, name in enumerate(self.names)}
        self._columns = {}
        self._bounds = {}    # items -> their (minimum, maximum) columns, for set_columns

    def column(self, name):
        """The item ``name`` of every servo, (servos,) integers in raw units; a view of the memory."""
        view = self._columns.get(name)
        if view is None:
            item = self.layout.item(name)
            view = self.memory[:, item.address:item.address + item.size].view(item.codec.format)[:, 0]
            self._columns[name] = view
        return view

    def set_columns(self, names, values):
        """The firmware's update of several items on every servo (read-only items included):
        ``values`` (items, servos) integers, each clipped to its item's range as ``ControlTable.set``
        does."""
        minimum, maximum = self.bounds(names)
        self.write_columns(names, np.minimum(np.maximum(np.asarray(values, dtype=np.int64), minimum), maximum))

    def bounds(self, names):
        """The items' (minimum, maximum), each an (items, 1) int64 array."""
        names = tuple(names)
        bounds = self._bounds.get(names)
        if bounds is None:
            items = [self.layout.item(name) for name in names]
            bounds = (np.array([[item.minimum] for item in items]), np.array([[item.maximum] for item in items]))
            self._bounds[names] = bounds
        return bounds

    def write_columns(self, names, values):
        """set_columns of values already within their items' ranges."""
        for name, row in zip(names, values):
            self.column(name)[:] = row


class ControlTableLayout:
    """The items of one servo model, by name and by address."""

    def __init__(self, items_config):
        self.items = {}
        for name, (address, size, access, memory, lo, hi, default) in items_config.items():
            self.items[name] = Item(name, int(address), int(size), str(access), str(memory), int(lo), int(hi),
                                    int(default))
        self.by_address = {item.address: item for item in self.items.values()}
        self.size = max(i.address + i.size for i in self.items.values())

    def item(self, name):
        try:
            return self.items[name]
        except KeyError:
            raise ControlTableError('unknown control table item %r' % name) from None

    def item_at(self, address):
        try:
            return self.by_address[address]
        except KeyError:
            raise ControlTableError('no control table item starts at address %d' % address) from None


class ControlTable:
    """One servo's memory. ``write`` is the bus's view (access rules enforced); ``set`` is the
    firmware's own update of read-only items."""

    def __init__(self, layout, overrides=None, memory=None):
        self.layout = layout
        self.memory = bytearray(layout.size) if memory is None else memory  # a TableBank's row, or its own
        for item in layout.items.values():
            self._store(item, item.default)
        for name, value in (overrides or {}).items():
            self._store(layout.item(name), int(value))
        self.listeners = []  # callables(item) after every accepted write

    def _store(self, item, value):
        item.codec.pack_into(self.memory, item.address, int(value))

    def get(self, name):
        """The value of an item (raw units)."""
        items = self.layout.items
        item = items[name] if name in items else self.layout.item(name)  # the firmware's hot path
        return item.codec.unpack_from(self.memory, item.address)[0]

    def set(self, name, value):
        """Firmware-side update (read-only items included); range still enforced."""
        items = self.layout.items
        item = items[name] if name in items else self.layout.item(name)
        item.codec.pack_into(self.memory, item.address, max(item.minimum, min(item.maximum, int(value))))

    def write(self, name, value):
        """A bus write of one item; raises ControlTableError when the servo would refuse it."""
        item = self.layout.item(name)
        value = int(value)
        refusal = self.refusal(item, value)
        if refusal:
            raise ControlTableError(refusal)
        self._store(item, value)
        for listener in self.listeners:
            listener(item)

    def refusal(self, item, value):
        """Why the servo would refuse a bus write of the integer ``value`` to ``item``, or None."""
        if not item.writable:
            return '%s is read-only' % item.name
        if not item.minimum <= value <= item.maximum:
            return '%s = %d is outside [%d, %d]' % (item.name, value, item.minimum, item.maximum)
        if item.memory == 'EEPROM' and self.get('torque_enable'):
            return '%s is in EEPROM: refused while torque is enabled' % item.name
        return None

    def write_bytes(self, start_name_or_address, data):
        """A raw write of bytes starting at an item (by name or address), as WriteControlTable
        does; every item covered must be whole and writable."""
        if isinstance(start_name_or_address, str):
            address = self.layout.item(start_name_or_address).address
        else:
            address = int(start_name_or_address)
        end = address + len(data)
        pending = []
        while address < end:
            item = self.layout.item_at(address)
            if address + item.size > end:
                raise ControlTableError('%d bytes do not cover %s (%d bytes)' % (len(data), item.name, item.size))
            offset = address - (end - len(data))
            value = int.from_bytes(bytes(data[offset:offset + item.size]), 'little', signed=item.signed)
            pending.append((item.name, value))
            address += item.size
            # skip the reserved gap to the next item, as the servo ignores reserved bytes
            while address < end and address not in self.layout.by_address:
                address += 1
        for name, value in pending:
            self.write(name, value)

    def read_bytes(self, address, length):
        """Raw bytes of the memory (a read of reserved bytes returns zeros)."""
        return bytes(self.memory[address:address + length])
