"""The raw control-table writes of ROBOTIS' interface (SyncWriteItem, WriteControlTable),
checked against the control table before they reach the bus. Values in Dynamixel units.

Each function returns None when the write went to the bus, or the reason it was refused.
"""
from op3_manager.errors import ControlTableError


def sync_write_item(bus, joints, item, per_joint):
    """One item for several joints (``per_joint``: joint -> raw value); ``joints``: the known ones."""
    layout = next(iter(bus.tables.values())).layout
    try:
        spec = layout.item(item)
    except ControlTableError as exc:
        return 'sync_write_item: %s' % exc
    for joint, value in per_joint.items():
        if joint not in joints:
            return 'sync_write_item: unknown joint %r' % joint
        if not spec.writable:
            return 'sync_write_item: %s is read-only' % item
        if not spec.minimum <= int(value) <= spec.maximum:
            return 'sync_write_item: %s = %d for %s is outside [%d, %d]' % (item, value, joint, spec.minimum,
                                                                           spec.maximum)
    bus.sync_write(item, {j: int(v) for j, v in per_joint.items()})
    return None


def write_control_table(bus, joints, joint, start_item, data_length, data):
    """Raw bytes from ``start_item`` on for one joint."""
    data = bytes(data)
    if joint not in joints:
        return 'write_control_table: unknown joint %r' % joint
    if data_length != len(data):
        return 'write_control_table: data_length %d but %d bytes' % (data_length, len(data))
    table = bus.tables[joint]
    try:
        item = table.layout.item(start_item)
        check_byte_write(table, item, data)
    except ControlTableError as exc:
        return 'write_control_table: %s' % exc
    bus.write_bytes(joint, start_item, data)
    return None


def check_byte_write(table, item, data):
    """Raise ControlTableError unless the bytes land on whole, writable items."""
    address, end = item.address, item.address + len(data)
    while address < end:
        current = table.layout.item_at(address)
        if not current.writable:
            raise ControlTableError('%s is read-only' % current.name)
        if address + current.size > end:
            raise ControlTableError('%d bytes do not cover %s' % (len(data), current.name))
        address += current.size
        while address < end and address not in table.layout.by_address:
            address += 1
