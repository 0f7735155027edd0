"""The hardware layer: XM430-W350 servos, the 2 Mbps bus, the PyBullet world (no ROS master)."""
import re

import numpy as np
import pytest

from op3_manager.hardware.control_table import ControlTable, ControlTableError, ControlTableLayout, TableBank
from op3_manager.hardware import firmware_kernel as kernel
from op3_manager.hardware.factory import build_hardware, load_hardware_config
from op3_manager.hardware.device import load_device
from op3_manager.hardware.units import Units
from op3_manager.robot.support import signed_distance, support_polygon

CYCLE = 0.008
W_NO_LOAD = 4.82
TAU_STALL = 4.1


@pytest.fixture(scope='module')
def device():
    return load_device(load_hardware_config()['servo'])


def rig(model, inertia=0.01, override=None):
    """All twenty servos on independent rotors of known inertia (the memory backend)."""
    return build_hardware(model, load_hardware_config(override), backend='memory', rigid_inertia=inertia,
                          initial_q=np.zeros(len(model.joint_names)))


def run(hw, seconds):
    for _ in range(int(round(seconds / CYCLE))):
        hw.bus.cycle(CYCLE)


def test_units_are_the_firmware_units(device):
    u = Units(device)
    assert u.rad_to_ticks(0.0) == 2048
    assert u.rad_to_ticks(np.pi) == 2048 + 2048
    assert u.ticks_to_rad(2049) == pytest.approx(0.0015340, abs=1e-7)
    # 0.229 rpm; the device file's 41.7079 units per rad/s rounds it (they differ by 2e-4)
    assert u.rad_s_per_unit * 41.7079 == pytest.approx(1.0, rel=5e-4)
    assert u.amps_to_units(0.00269 * 10) == 10
    # the per-joint scalar forms agree with the array forms, half-ticks included
    rng = np.random.default_rng(3)
    rads = np.concatenate([rng.uniform(-3.2, 3.2, 2000), (np.arange(-50, 50) + 0.5) * u.rad_per_tick])
    for rad in rads:
        for value in (float(rad), np.float64(rad)):
            tick = u.rad_to_tick(value)
            assert type(tick) is int and tick == int(u.rad_to_ticks(value))
            assert type(u.tick_to_rad(tick)) is float and u.tick_to_rad(tick) == float(u.ticks_to_rad(tick))


def test_control_table_by_name_and_address(device):
    table = ControlTable(ControlTableLayout(device['control_table']), {'ID': 14})
    assert table.get('ID') == 14 and table.get('model_number') == 1020
    table.write('position_p_gain', 640)
    assert table.get('position_p_gain') == 640
    table.write_bytes(116, (3000).to_bytes(4, 'little'))  # goal_position by address
    assert table.get('goal_position') == 3000
    table.write_bytes('position_d_gain', bytes([1, 0, 2, 0, 3, 0]))  # D, I, P in one packet
    assert (table.get('position_d_gain'), table.get('position_i_gain'), table.get('position_p_gain')) == (1, 2, 3)
    assert table.read_bytes(116, 4) == (3000).to_bytes(4, 'little')
    with pytest.raises(ControlTableError, match='read-only'):
        table.write('present_position', 5)
    with pytest.raises(ControlTableError, match='outside'):
        table.write('pwm_limit', 900)
    with pytest.raises(ControlTableError, match='unknown'):
        table.write('turbo', 1)
    table.write('goal_position', -5)  # signed items round-trip negative values
    assert table.get('goal_position') == -5


def test_table_bank_columns_are_the_tables_items(device):
    layout = ControlTableLayout(device['control_table'])
    bank = TableBank(layout, ['a', 'b'], {'a': {'ID': 1}, 'b': {'ID': 2, 'position_p_gain': 1234}})
    assert list(bank.column('ID')) == [1, 2] and bank.tables['b'].get('position_p_gain') == 1234
    bank.tables['a'].write('goal_position', -5)          # a table's write is the column's value
    assert bank.column('goal_position')[0] == -5
    bank.column('position_d_gain')[1] = 77               # and a column's write the table's
    assert bank.tables['b'].get('position_d_gain') == 77
    # the firmware's update of every servo: clipped to each item's range, as ControlTable.set does
    bank.set_columns(('present_position', 'present_velocity', 'present_current', 'present_pwm'),
                     [[3000, -7], [5, 2000], [-40, 0], [100, -900]])
    expected = [(3000, 5, -40, 100), (-7, 1023, 0, -885)]
    for name, values in zip(('a', 'b'), expected):
        table = bank.tables[name]
        assert tuple(table.get(n) for n in ('present_position', 'present_velocity', 'present_current',
                                            'present_pwm')) == values
    with pytest.raises(ControlTableError, match='unknown'):
        bank.column('turbo')


def test_sync_write_is_each_servos_write(model):
    """A sync write to several servos takes and refuses exactly what each table's write does."""
    hw = rig(model)
    one_by_one = rig(model)
    overload = 1 << 5
    for servos in (hw.servos, one_by_one.servos):   # r_sho_roll in error: its torque stays off
        servos.bank.set_error(model.joint_index['r_sho_roll'], overload)
    packets = [('goal_position', {'r_knee': 2100, 'l_knee': 10 ** 6, 'head_pan': -3}),
               ('position_p_gain', {'r_knee': 900, 'l_knee': 17000}),
               ('return_delay_time', {'r_el': 3}),                     # EEPROM, torque on: refused
               ('present_position', {'r_el': 3}),                      # read-only: refused
               ('torque_enable', {'head_tilt': 0, 'head_pan': 1, 'r_sho_roll': 1})]
    refused = []
    for item, values in packets:
        refused += [(joint, item, reason) for joint, reason in hw.servos.sync_write(item, values)]
        for joint, value in values.items():
            try:
                one_by_one.servos.tables[joint].write(item, value)
            except ControlTableError as exc:
                refused.remove((joint, item, str(exc)))
    assert refused == []
    assert bytes(hw.servos.table_bank.memory) == bytes(one_by_one.servos.table_bank.memory)
    assert hw.servos.tables['r_sho_roll'].get('torque_enable') == 0
    for name in ('goal_position', 'position_p_gain', 'torque_enable'):
        assert np.array_equal(hw.servos.bank.value(name), one_by_one.servos.bank.value(name))
    q = np.zeros(len(model.joint_names))
    assert np.array_equal(hw.servos.bank.firmware_step(q, q), one_by_one.servos.bank.firmware_step(q, q))


def test_eeprom_write_refused_with_torque_on(device, model):
    table = ControlTable(ControlTableLayout(device['control_table']))
    table.write('operating_mode', 3)  # torque off: accepted
    table.write('torque_enable', 1)
    with pytest.raises(ControlTableError, match='EEPROM'):
        table.write('operating_mode', 1)
    assert table.get('operating_mode') == 3
    # through the bus: refused, counted, reported, nothing changed
    hw = rig(model)
    hw.bus.write('r_knee', 'max_position_limit', 3000)
    run(hw, 2 * CYCLE)
    assert hw.bus.stats.refused_writes == 1
    assert hw.bus.write_errors[0][0] == 'r_knee' and 'EEPROM' in hw.bus.write_errors[0][2]
    assert hw.servos.tables['r_knee'].get('max_position_limit') == 4095


def test_step_response_respects_the_no_load_speed(model):
    """A 0.5 rad goal step with P 800 on a rotor of 0.01 kg.m^2 settles, never above 4.82 rad/s."""
    hw = rig(model, inertia=0.01)
    units = hw.servos.units
    i = model.joint_index['r_el']
    hw.bus.sync_write('goal_position', {'r_el': int(units.rad_to_ticks(0.5))})
    speeds, positions = [], []
    for _ in range(int(1.5 / CYCLE)):
        hw.bus.cycle(CYCLE)
        q, v = hw.world.joint_states()
        speeds.append(abs(v[i]))
        positions.append(q[i])
    assert max(speeds) < W_NO_LOAD
    assert hw.servos.peak_speed[i] < W_NO_LOAD
    assert max(speeds) > 1.0  # it did move briskly
    settled = np.array(positions[-25:])
    assert np.all(np.abs(settled - 0.5) < 4 * units.rad_per_tick)


def test_stalled_joint_never_exceeds_stall_torque(model):
    hw = rig(model, inertia=1e6, override={'servo': {'overload_time': 100.0}})  # a locked shaft
    for name in ('r_knee', 'l_hip_pitch'):
        hw.bus.sync_write('goal_position', {name: 4000})
    run(hw, 0.5)
    i = model.joint_index['r_knee']
    assert hw.servos.peak_torque[i] <= TAU_STALL + 1e-9
    assert hw.servos.peak_torque[i] > 0.99 * TAU_STALL  # it is pushing as hard as it can


def test_present_position_is_quantized_to_ticks(model):
    hw = rig(model)
    hw.bus.sync_write('goal_position', {'head_pan': 2048 + 301})
    run(hw, 0.3)
    run(hw, CYCLE)  # one more: the read of this cycle is the sample of the last one
    q, _ = hw.world.joint_states()
    read = hw.bus.bulk_read().values['head_pan']['present_position']
    assert isinstance(read, int)
    true_ticks = q[model.joint_index['head_pan']] / hw.servos.units.rad_per_tick + 2048
    assert abs(read - true_ticks) <= 0.5 + 1e-9
    assert read != true_ticks  # the reading is a tick, the shaft is somewhere between ticks


def test_overload_trips_and_drops_torque(model):
    hw = rig(model, inertia=1e6, override={'servo': {'overload_time': 0.4}})
    hw.bus.sync_write('goal_position', {'l_knee': 4000})
    run(hw, 0.3)
    table = hw.servos.tables['l_knee']
    assert table.get('hardware_error_status') == 0 and table.get('torque_enable') == 1
    run(hw, 0.3)
    assert table.get('hardware_error_status') & (1 << 5)
    assert table.get('torque_enable') == 0
    assert hw.servos.bank.torque[model.joint_index['l_knee']] == 0.0
    assert hw.bus.bulk_read().errors['l_knee'] & (1 << 5)
    # torque cannot come back until a reboot
    hw.bus.write('l_knee', 'torque_enable', 1)
    run(hw, 2 * CYCLE)
    assert table.get('torque_enable') == 0
    hw.servos.bank.reboot(model.joint_index['l_knee'])
    assert table.get('hardware_error_status') == 0


def test_packet_loss_keeps_last_values_and_counts(model):
    hw = rig(model, override={'bus': {'faults': {'read_loss_probability': 0.1, 'seed': 3}}})
    cycles = 300
    previous = hw.bus.bulk_read()
    lost_seen = 0
    for k in range(cycles):
        hw.bus.sync_write('goal_position', {n: 2048 + (k % 50) * 4 for n in model.joint_names})
        hw.bus.cycle(CYCLE)
        now = hw.bus.bulk_read()
        for name in now.lost:
            assert now.values[name] == previous.values[name]
        lost_seen += len(now.lost)
        previous = now
    total = cycles * len(model.joint_names)
    assert hw.bus.stats.lost_packets == lost_seen
    assert 0.07 * total < lost_seen < 0.13 * total  # 10 % within binomial bounds (6000 packets)


def test_silent_and_overloaded_servos(model):
    hw = rig(model, override={'bus': {'faults': {'silent_joints': ['head_tilt'], 'overloaded_joints': ['r_el']}}})
    before = hw.bus.bulk_read().values['head_tilt']['present_position']
    hw.bus.sync_write('goal_position', {'head_tilt': 2500})
    run(hw, 0.2)
    read = hw.bus.bulk_read()
    assert 'head_tilt' in read.lost and read.values['head_tilt']['present_position'] == before
    assert hw.servos.tables['head_tilt'].get('goal_position') != 2500  # it never heard the write
    assert read.errors['r_el'] & (1 << 5)
    assert hw.bus.stats.losses_by_joint['head_tilt'] == 25


def test_one_cycle_pipeline(model):
    hw = rig(model)
    table = hw.servos.tables['r_knee']
    hw.bus.sync_write('goal_position', {'r_knee': 2100})  # written in cycle k
    hw.bus.cycle(CYCLE)
    assert table.get('goal_position') != 2100  # not yet at the servo during cycle k
    hw.bus.cycle(CYCLE)
    assert table.get('goal_position') == 2100  # reached it at the start of cycle k+1
    # a read in cycle k is what was sampled at the end of cycle k-1
    sampled = table.get('present_position')
    assert hw.bus.bulk_read().values['r_knee']['present_position'] == sampled


def test_bus_time_for_twenty_servos(model):
    hw = rig(model)
    t = hw.bus.cycle_bus_time()
    assert 3.2e-3 < t < 3.6e-3
    hw.bus.sync_write('goal_position', {n: 2048 for n in model.joint_names})
    hw.bus.cycle(CYCLE)
    hw.bus.cycle(CYCLE)
    assert hw.bus.stats.last_cycle_bus_time == pytest.approx(t)


@pytest.fixture(scope='module')
def standing(model):
    """The OP3 in PyBullet holding its init pose with P 800 for 10 s, ground truth logged."""
    hw = build_hardware(model, load_hardware_config())
    w = hw.world
    log = {'zmp_inside': [], 'tilt': [], 'z': [], 'other_contacts': set(), 'fz': []}
    for _ in range(int(10.0 / CYCLE)):
        hw.bus.cycle(CYCLE)
        contacts = w.contacts()
        zmp = w.zmp(contacts)
        polygon = support_polygon([w.sole_pose('left'), w.sole_pose('right')], model.sole_size)
        log['zmp_inside'].append(zmp is not None and signed_distance(polygon, zmp) <= 0.0)
        log['tilt'].append(np.degrees(w.torso_tilt()))
        log['z'].append(w.torso_pose()[2, 3])
        log['other_contacts'].update(w.non_sole_ground_contacts(contacts))
        log['fz'].append(sum(c[2] for c in contacts))
    log['imu'] = w.imu()
    yield hw, log
    hw.close()


def test_op3_holds_its_init_pose_for_ten_seconds(standing):
    _, log = standing
    assert all(log['zmp_inside'])
    assert max(log['tilt']) < 20.0
    assert min(log['z']) > 0.10  # the squat: body_link about 0.13 m up
    assert not log['other_contacts']
    assert np.mean(log['fz'][-100:]) == pytest.approx(3.14747 * 9.81, rel=0.02)


def test_imu_at_rest(standing):
    hw, _ = standing
    imu = hw.world.imu()
    assert np.abs(imu['gyro']).max() < 0.05
    assert np.linalg.norm(imu['acc']) == pytest.approx(9.81, rel=0.02)


def test_push_moves_the_torso(model):
    hw = build_hardware(model, load_hardware_config())
    run(hw, 0.5)
    x0 = hw.world.torso_pose()[0, 3]
    hw.world.push([15.0, 0.0, 0.0], 0.1)
    run(hw, 0.2)
    assert hw.world.torso_pose()[0, 3] - x0 > 0.005
    hw.close()


def test_lockstep_is_bit_identical(model):
    digests = []
    for _ in range(2):
        hw = build_hardware(model, load_hardware_config())
        for k in range(150):
            hw.bus.sync_write('goal_position', {'l_sho_pitch': 2048 + 4 * k, 'r_knee': 2048 - 700 - k})
            hw.bus.cycle(CYCLE)
        digests.append(hw.world.state_digest())
        hw.close()
    assert digests[0] == digests[1]


def test_compiled_substeps_are_the_pybullet_modules_to_the_bit(model):
    """The substeps through PyBullet's C API (pybullet_c_api.py) against the same substeps
    through the pybullet module, cycle by cycle: the physical state, the ground truth's sample,
    the IMU and the bus's reads to the bit, through goal changes, a push (one substep a call)
    and servos driven to their overload error (the kernel stops at the overload margin); the
    packed sample the hardware process sends (one compiled call on the C API's path) is the
    module path's sample packed, byte for byte."""
    from op3_manager.hardware.ground_truth import pack_truth_sample
    override = {'servo': {'overload_time': 0.05}}
    worlds = []
    for compiled in (False, True):
        cfg = load_hardware_config(override)
        cfg['world']['compiled_substeps'] = compiled
        worlds.append(build_hardware(model, cfg))
    module, compiled = worlds
    try:
        assert not module.world.compiled and compiled.world.compiled
        for k in range(250):
            seen = []
            for hw in worlds:
                goals = {'l_sho_pitch': 2048 + 4 * k, 'r_knee': 2048 - 700 - k}
                if k >= 150:
                    goals.update(l_el=4000, r_hip_pitch=600)   # far beyond what the joints can reach at once
                hw.bus.sync_write('goal_position', goals)
                if k == 40:
                    hw.world.push((10.0, 14.0, 0.0), 0.1)
                hw.bus.cycle(CYCLE)
                packed = hw.world.packed_truth_sample()   # through the C API's kernel on the compiled path
                sample = hw.world.truth_sample()
                assert packed == pack_truth_sample(sample), 'cycle %d' % k
                seen.append((hw.world.state_digest(), sample, hw.world.imu(), hw.bus.bulk_read().rows))
            (digest0, sample0, imu0, rows0), (digest1, sample1, imu1, rows1) = seen
            assert digest0 == digest1 and rows0 == rows1, 'cycle %d' % k
            assert compiled.world._imu_state[1] is None   # the IMU's readings from the compiled cycle end
            for name in ('time', 'base', 'base_twist', 'link_coms', 'soles', 'contacts', 'cycle_pressure',
                         'cycle_foot_force'):
                assert getattr(sample0, name) == getattr(sample1, name), 'cycle %d: %s' % (k, name)
            for key in ('orientation', 'gyro', 'acc'):
                assert np.array_equal(imu0[key], imu1[key]), 'cycle %d: %s' % (k, key)
            assert module.world.cycle_physics_seconds > 0 and compiled.world.cycle_physics_seconds > 0
        tripped = [hw.servos.bank.value('hardware_error_status').copy() for hw in worlds]
        assert np.array_equal(tripped[0], tripped[1]) and np.count_nonzero(tripped[1]), tripped
        assert sample1.contacts and len({name for name, _ in sample1.contacts}) >= 2
    finally:
        for hw in worlds:
            hw.close()


def test_the_compiled_tanh_is_numpys():
    """The kernel's tanh of the speed over the smoothing speed is numpy's own loop: the bits of
    servo.py's np.tanh, over speeds from 1e-9 to 50 rad/s of either sign."""
    from op3_manager.hardware import pybullet_c_api as c_api
    rng = np.random.default_rng(3)
    speed = np.full(20, 0.02)
    ratio, smoothed = np.zeros(20), np.zeros(20)
    _, call, _ = keep = c_api._tanh_loop(ratio, smoothed)
    for _ in range(2000):
        v = rng.choice([-1.0, 1.0], 20) * 10.0 ** rng.uniform(-9, np.log10(50.0), 20)
        assert c_api.smooth_speeds(call, v, speed, ratio) == c_api.OK
        assert np.array_equal(smoothed, np.tanh(v / speed))
    del keep


def test_the_c_api_handle_is_had_only_where_it_answers():
    """client_handle: the live client's handle (the same bodies as the module's), None for a
    client that is not connected; a file that is not ELF has no symbols."""
    import pybullet
    from op3_manager.hardware import pybullet_c_api as c_api
    from op3_manager import config as cfg
    client = pybullet.connect(pybullet.DIRECT)
    try:
        plane = pybullet.createMultiBody(0, pybullet.createCollisionShape(pybullet.GEOM_PLANE, physicsClientId=client),
                                         physicsClientId=client)
        assert c_api.client_handle(client, plane)
        assert c_api.client_handle(c_api.MAX_PHYSICS_CLIENTS - 1, plane) is None
    finally:
        pybullet.disconnect(client)
    assert c_api.client_handle(client, plane) is None
    assert c_api._elf_symbols(cfg.package_path('config/hardware.yaml'), ('sPhysicsClients1',)) == {}


def test_support_polygon_geometry():
    pose = np.eye(4)
    square = support_polygon([pose], (0.2, 0.1))
    assert len(square) == 4
    assert signed_distance(square, [0.0, 0.0]) == pytest.approx(-0.05)
    assert signed_distance(square, [0.15, 0.0]) == pytest.approx(0.05)
    right = np.eye(4)
    right[1, 3] = -0.3
    both = support_polygon([pose, right], (0.2, 0.1))
    assert signed_distance(both, [0.0, -0.15]) < 0  # between the feet: inside the hull


def assert_same_truth(a, b, where):
    """Two GroundTruths equal in every value, to the bit."""
    for name in ('time', 'torso_pose', 'zmp', 'zmp_last_substep', 'non_sole_contacts', 'normal_force', 'com'):
        x, y = getattr(a, name), getattr(b, name)
        assert (x is None and y is None) or np.array_equal(x, y), '%s: %s' % (where, name)
    for part in (0, 1):
        assert np.array_equal(a.torso_twist[part], b.torso_twist[part]), where
    for side in ('left', 'right'):
        assert np.array_equal(a.sole_poses[side], b.sole_poses[side]), where
        fa, fb = a.feet[side], b.feet[side]
        assert np.array_equal(fa.force, fb.force) and fa.normal_force == fb.normal_force, where
        assert (fa.cop is None and fb.cop is None) or np.array_equal(fa.cop, fb.cop), where
        assert fa.cycle_normal_force == fb.cycle_normal_force, where


def test_a_packed_truth_sample_gives_the_same_values_back(model):
    """What the hardware process sends (ground_truth.pack_truth_sample): every value back, as
    Python floats, and the same GroundTruth to the bit; standing (contacts) and before any
    cycle (no pressure summed yet)."""
    from op3_manager.hardware.ground_truth import pack_truth_sample, unpack_truth_sample
    hw = build_hardware(model, load_hardware_config())
    try:
        samples = [hw.world.truth_sample()]
        run(hw, 0.3)
        samples.append(hw.world.truth_sample())
        assert samples[1].contacts and samples[1].cycle_pressure is not None and samples[0].cycle_pressure is None
        for sample in samples:
            back = unpack_truth_sample(pack_truth_sample(sample))
            for name in ('time', 'base', 'base_twist', 'link_coms', 'soles', 'contacts', 'cycle_pressure',
                         'cycle_foot_force'):
                assert getattr(back, name) == getattr(sample, name) or (
                    name == 'cycle_pressure' and list(getattr(back, name)) == list(getattr(sample, name))), name
            assert type(back.time) is float and all(type(v) is float for v in back.link_coms[0])
            model_ = hw.world.truth_model
            assert_same_truth(model_.truth(sample), model_.truth(back), 'packed')
    finally:
        hw.close()


def test_hardware_process_reads_what_the_hardware_in_process_reads(model):
    """The process simulates each cycle before its request arrives (process.py): the manager
    must still read, cycle by cycle, exactly what the same hardware in its own process gives,
    the ground truth included. Each runs the same 60 cycles on its own, so that the process is
    the slower side and sends its TruthSample packed; then both in step, so that the manager is
    the slower side and the process makes the GroundTruth itself."""
    from op3_manager.hardware.factory import build_hardware_process
    hw_cfg = load_hardware_config()
    local, remote = build_hardware(model, hw_cfg), build_hardware_process(model, hw_cfg)

    def cycle(hw, k):
        read = hw.bus.bulk_read()
        out = (read.values, read.lost, read.errors, hw.world.imu(), hw.bus.stats.cycles,
               hw.bus.stats.last_cycle_bus_time, hw.world.ground_truth(), list(hw.bus.write_errors))
        hw.bus.sync_write('goal_position', {'l_sho_pitch': 2048 + 6 * k, 'r_knee': 2048 - 700 - 3 * k})
        if k == 20:
            hw.bus.sync_write('position_p_gain', {'r_knee': 1600})
            hw.bus.write('l_knee', 'model_number', 7)  # refused (read-only): reported in cycle k+2
        hw.bus.cycle(CYCLE)
        return out

    try:
        alone = {hw: [cycle(hw, k) for k in range(60)] for hw in (local, remote)}
        in_step = [(cycle(local, k), cycle(remote, k)) for k in range(60, 120)]
        for k, (a, b) in enumerate(list(zip(alone[local], alone[remote])) + in_step):
            (v0, lost0, err0, imu0, n0, t0, truth0, w0), (v1, lost1, err1, imu1, n1, t1, truth1, w1) = a, b
            assert v0 == v1 and lost0 == lost1 and err0 == err1 and n0 == n1 and t0 == t1, 'cycle %d' % k
            for key in ('orientation', 'gyro', 'acc'):
                assert np.array_equal(imu0[key], imu1[key]), 'cycle %d %s' % (k, key)
            assert_same_truth(truth0, truth1, k)
            assert [e[:2] for e in w0] == [e[:2] for e in w1], 'cycle %d' % k
            if k == 22:
                assert w0
    finally:
        local.close()
        remote.close()


def test_a_wrench_request_is_refused_with_its_reason():
    from op3_manager.hardware.disturbances import BodyWrench, DisturbanceLimits, WrenchRefused, check
    limits = DisturbanceLimits(max_force=100.0, max_torque=20.0, max_duration=5.0)
    links = {'body_link': -1, 'r_el_link': 5}

    def wrench(**change):
        values = dict(link='body_link', reference_frame='world', point=(0.0, 0.0, 0.0), force=(10.0, 0.0, 0.0),
                      torque=(0.0, 0.0, 0.0), start=0.0, duration=0.1)
        values.update(change)
        return BodyWrench(**values)
    check(wrench(), links, limits)
    check(wrench(reference_frame='r_el_link', duration=5.0), links, limits)
    for change, phrase in [({'link': 'tail_link'}, "unknown link 'tail_link'"),
                           ({'reference_frame': 'map'}, "unknown reference frame 'map'"),
                           ({'force': (float('nan'), 0.0, 0.0)}, 'NaN'),
                           ({'force': (80.0, 80.0, 0.0)}, '113.1 N is over the 100 N'),
                           ({'torque': (0.0, 0.0, 25.0)}, 'torque of 25.0 N.m'),
                           ({'duration': -0.1}, 'outside [0, 5.0] s'), ({'duration': 5.5}, 'outside [0, 5.0] s')]:
        with pytest.raises(WrenchRefused, match=re.escape(phrase)):
            check(wrench(**change), links, limits)


def test_a_wrench_acts_from_its_start_for_its_duration_only(model):
    hw = build_hardware(model, load_hardware_config())
    run(hw, 0.5)
    x0 = hw.world.torso_pose()[0, 3]
    com = hw.world.base_com_in_link()
    hw.world.apply_body_wrench('body_link', 'world', com, (15.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.2, 0.1)
    run(hw, 0.2)
    assert abs(hw.world.torso_pose()[0, 3] - x0) < 1e-4            # not started yet
    assert len(hw.world.disturbances.active(hw.world.time)) == 1
    run(hw, 0.2)
    assert hw.world.torso_pose()[0, 3] - x0 > 0.005                 # pushed forward
    assert hw.world.disturbances.pending == []                      # over and forgotten
    hw.close()


def test_a_wrench_in_a_links_axes_is_that_links_rotation_of_the_world_one(model):
    """The same push given in world axes and in the axes of a turned link (the left knee's):
    the robot moves the same (the link turns a little during the push: within 1 mm of 6 mm)."""
    ends = []
    for frame in ('world', 'l_knee_link'):
        hw = build_hardware(model, load_hardware_config())
        run(hw, 0.5)
        start = hw.world.torso_pose()[:3, 3]
        force = np.array([15.0, 0.0, 0.0])
        if frame != 'world':
            rotation = hw.world.link_pose(frame)[:3, :3]
            assert abs(rotation[0, 0]) < 0.9          # a turned frame, or the test proves nothing
            force = rotation.T @ force
        hw.world.apply_body_wrench('body_link', frame, hw.world.base_com_in_link(), force, (0.0, 0.0, 0.0), 0.0, 0.1)
        run(hw, 0.2)
        ends.append(hw.world.torso_pose()[:3, 3] - start)
        hw.close()
    assert ends[0][0] > 0.005
    assert np.linalg.norm(ends[1] - ends[0]) < 0.001


def test_the_cycle_zmp_of_a_robot_standing_still_is_under_its_com_and_quiet():
    """The judge's ZMP (the contact forces averaged over the cycle's substeps) against the last
    substep's contact solve: standing still, it scatters a fifth as much or less, around the CoM."""
    from op3_manager.evaluation.standing_zmp import standing_zmp_noise
    noise = standing_zmp_noise(stand_until=10.0, window=1.5)
    for axis in range(2):
        assert noise.cycle_std[axis] < 0.2 * noise.last_substep_std[axis]
        assert abs(noise.cycle_mean_from_com[axis]) < 0.001


def _numpy_firmware(bank, position, velocity, integral, vel_integral, prev_error):
    """The firmware period of servo.py written as numpy operations on the bank's cached items (the
    model's equations, the order of operations the compiled kernel must keep): (joint torque,
    motor torque, PWM, at the overload margin) and the updated integrators and last error."""
    a = bank.value
    kpp, kpi = a('position_p_gain') / bank.p_div, a('position_i_gain') / bank.i_div
    kpd = a('position_d_gain') / bank.d_div
    cap = np.minimum(a('pwm_limit'), a('goal_pwm'))
    goal = np.minimum(np.maximum(a('goal_position'), a('min_position_limit')), a('max_position_limit'))
    error = (goal - bank.zero_tick) - np.rint(position * (1.0 / bank.rad_per_tick))
    if bank.backlash_ticks > 0.0:
        error = np.sign(error) * np.maximum(np.abs(error) - 0.5 * bank.backlash_ticks, 0.0)
    integral = integral + error
    if np.any(kpi):   # without an I gain anywhere, no I term (0 * I could turn a -0.0 into 0.0)
        command = kpp * error + kpi * integral + kpd * (error - prev_error)
    else:
        command = kpp * error + kpd * (error - prev_error)
    mode = a('operating_mode')
    if np.any(mode != 3):   # the velocity loop runs only when some servo is not in position mode
        vel_error = a('goal_velocity') - velocity / bank.rad_s_per_vel_unit
        vel_integral = vel_integral + vel_error
        velocity_command = a('velocity_p_gain') / 128.0 * vel_error + a('velocity_i_gain') / 65536.0 * vel_integral
        command = np.where(mode == 3, command, velocity_command)
    pwm = np.minimum(np.maximum(command, -cap), cap)
    torque = bank.tau_stall * (pwm / bank.pwm_full - velocity / bank.w_no_load)
    torque = np.where(mode == 0, a('goal_current') * bank.current_unit / bank.i_stall * bank.tau_stall, torque)
    limit = np.minimum(a('current_limit') * bank.current_unit / bank.i_stall * bank.tau_stall, bank.tau_stall)
    driving = ((a('torque_enable') > 0) & (a('hardware_error_status') == 0)).astype(float)
    torque = np.minimum(np.maximum(torque, -limit), limit) * driving
    at_limit = driving * (np.abs(command) >= bank.overload_margin * cap)
    friction = bank.viscous * velocity + bank.coulomb * np.tanh(velocity / bank.coulomb_speed)
    return (torque - friction, torque, pwm, at_limit), (integral, vel_integral, error)


@pytest.mark.parametrize('backlash, every_mode', [(0.0, False), (0.0, True), (0.0044, True)])
def test_the_compiled_firmware_is_the_numpy_model_to_the_bit(model, backlash, every_mode):
    """firmware_kernel.py against the model's equations in numpy: the walk's case (every servo in
    position mode, driving, no I gain) and every mode at once (position servos with and without
    an I gain, velocity and current mode, a servo with its torque off); random joint states (some
    at rest), the same values to the last bit."""
    hw = rig(model, override={'servo': {'backlash': backlash, 'overload_time': 100.0}})
    servos, names, rng = hw.servos, model.joint_names, np.random.default_rng(7)
    if every_mode:
        servos.sync_write('position_i_gain', {names[0]: 300, names[1]: 50})
        for mode, joints in ((1, names[2:5]), (0, names[5:7])):
            for joint in joints:
                servos.tables[joint].write('torque_enable', 0)
                servos.tables[joint].write('operating_mode', mode)
                servos.tables[joint].write('torque_enable', 1)
        servos.sync_write('goal_velocity', dict(zip(names[2:5], (150, -80, 0))))
        servos.sync_write('goal_current', dict(zip(names[5:7], (400, -250))))
        servos.sync_write('torque_enable', {names[8]: 0})
    bank = servos.bank
    n = len(names)
    for k in range(200):
        if k % 50 == 0:
            servos.sync_write('goal_position', dict(zip(names, rng.integers(0, 4096, n).tolist())))
        q, v = rng.normal(0.0, 1.0, n), rng.normal(0.0, 2.0, n) * (rng.random(n) > 0.2)
        expected, state = _numpy_firmware(bank, q, v, bank.integral.copy(), bank.vel_integral.copy(),
                                          bank.prev_error.copy())
        joint_torque = bank.firmware_step(q, v)
        for got, want in zip((joint_torque, bank.torque, bank.pwm), expected[:3]):
            assert got.tobytes() == want.tobytes()
        assert np.array_equal(bank.state[kernel.AT_LIMIT], expected[3])
        for got, want in zip((bank.integral, bank.vel_integral, bank.prev_error), state):
            assert got.tobytes() == want.tobytes()


def test_a_niceness_the_process_may_not_take_is_reported_not_raised(monkeypatch):
    """The hardware process asks for ``process.nice`` (lockstep: ``lockstep_nice``, a lower one);
    where lowering it is not permitted it keeps the niceness it had and says both."""
    import os
    from op3_manager.hardware import process
    current = os.nice(0)
    assert process._renice(0) == (current, current)

    def refused(increment):
        if increment < 0:
            raise PermissionError(1, 'Operation not permitted')
        return current + increment
    monkeypatch.setattr(os, 'nice', refused)
    assert process._renice(-10) == (current - 10, current)
    assert process._renice(3) == (current + 3, current + 3)
