"""The physics step's own calls through PyBullet's C API, compiled: the servos' firmware, their
torques, the step and the ground's push of a cycle's 1 kHz substeps in one call from Python; and
the links' states the ground truth reads.

Why: through the ``pybullet`` module, a substep's joint-state query, torque command and contact
query cost 11, 4 and 11 us here, most of it Python objects made and read (a tuple of nine
floats per joint, of fourteen fields per contact point). The same commands through the C API
that module is built on cost 3-4 us each, in the library itself.

How: ``pybullet.connect`` keeps each client's handle in a table private to the module
(``sPhysicsClients1``). The wheel is not stripped, so the table's offset is in its ELF symbol
table; ``client_handle`` reads it there, checks the symbol is that table (1024 pointers) and
the handle it holds answers as the client does (the same bodies), and otherwise returns None:
the world then uses the ``pybullet`` module as before. The commands are those the module's
own functions send (pybullet.c: getJointStates, setJointMotorControlArray in TORQUE_CONTROL,
stepSimulation, getContactPoints of the robot and the plane), so the physics is the same to
the bit; test_hardware.py checks it against the module's path.

Units: rad, rad/s, N.m, N, m, world axes; the wall seconds of the step as ``time.perf_counter``
counts them (CLOCK_MONOTONIC).
"""
import ctypes
import mmap
import struct

import numba
import numpy as np
import pybullet
from numba.core import types

from op3_manager.hardware.firmware_kernel import firmware_period
from op3_manager.native_calls import foreign_call, precompile

MAX_PHYSICS_CLIENTS = 1024            # pybullet.c's client table
CONTACT_CAPACITY = 256                 # contact points a substep may report (four per touching link)

# EnumSharedMemoryServerStatus (SharedMemoryPublic.h): every command's status is checked against
# them, a mismatch raises (the state request's is checked once when the world is built)
ACTUAL_STATE_UPDATE_COMPLETED = 21
CONTACT_POINT_INFORMATION_COMPLETED = 39
DESIRED_STATE_RECEIVED_COMPLETED = 25
STEP_FORWARD_SIMULATION_COMPLETED = 26

# struct b3ContactPointData: 5 ints and padding (24 bytes), then 19 doubles (176 bytes)
CONTACT_BYTES = 176
CONTACT_LINK_A = 3          # int32 index: m_linkIndexA (the robot's link)
CONTACT_POSITION_ON_B = 6   # float64 index: m_positionOnBInWS (the ground's point), 3 doubles
CONTACT_NORMAL_FORCE = 13   # float64 index: m_normalForce

# a contact row of the ground truth (world.py's ``_contact_rows``): normal force, normal (3),
# first friction force and its direction (3), second and its direction (3), the point on the ground (3)
CONTACT_ROW = np.array([13, 9, 10, 11, 14, 16, 17, 18, 15, 19, 20, 21, 6, 7, 8], dtype=np.int64)

# the kernel's result codes
OK = 0
FAILED = -1                 # a command did not complete
TOO_MANY_CONTACTS = -2


def _elf_symbols(path, names):
    """{name: (value, size)} of ``names`` in a 64-bit little-endian ELF's symbol tables."""
    with open(path, 'rb') as f, mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ) as data:
        if data[:6] != b'\x7fELF\x02\x01':
            return {}
        section_offset, = struct.unpack_from('<Q', data, 0x28)
        entry_size, count = struct.unpack_from('<HH', data, 0x3A)
        sections = [struct.unpack_from('<IIQQQQIIQQ', data, section_offset + i * entry_size) for i in range(count)]
        found = {}
        for kind, _, _, offset, size, link in ((s[1], s[2], s[3], s[4], s[5], s[6]) for s in sections):
            if kind not in (2, 11):   # SHT_SYMTAB, SHT_DYNSYM
                continue
            strings = sections[link]
            table = data[strings[4]:strings[4] + strings[5]]
            symbols = np.frombuffer(data[offset:offset + size], dtype=np.dtype(
                [('name', '<u4'), ('info', 'u1'), ('other', 'u1'), ('shndx', '<u2'), ('value', '<u8'),
                 ('size', '<u8')]))
            for name in names:
                if name in found:
                    continue
                at = table.find(b'\0' + name.encode() + b'\0')
                while at >= 0:
                    hit = symbols[symbols['name'] == at + 1]
                    if len(hit):
                        found[name] = (int(hit[0]['value']), int(hit[0]['size']))
                        break
                    at = table.find(b'\0' + name.encode() + b'\0', at + 1)
        return found


_LIBRARY = []   # [the loaded pybullet library, its symbols] once looked up


def _library():
    if not _LIBRARY:
        library = ctypes.CDLL(pybullet.__file__)   # the module already loaded: the same library
        _LIBRARY.extend([library, _elf_symbols(pybullet.__file__, ('sPhysicsClients1', 'b3ConnectPhysicsDirect'))])
    return _LIBRARY


def _function(library, name, argtypes, restype):
    function = getattr(library, name)
    function.argtypes, function.restype = argtypes, restype
    return function


H, INT, D = ctypes.c_uint64, ctypes.c_int, ctypes.c_double   # handles and addresses are passed as integers


def client_handle(client, body):
    """The C API's handle of a ``pybullet`` client, or None where it cannot be had and checked."""
    library, symbols = _library()
    table, anchor = symbols.get('sPhysicsClients1'), symbols.get('b3ConnectPhysicsDirect')
    if table is None or anchor is None or table[1] != 8 * MAX_PHYSICS_CLIENTS or not 0 <= client < MAX_PHYSICS_CLIENTS:
        return None
    base = ctypes.cast(library.b3ConnectPhysicsDirect, ctypes.c_void_p).value - anchor[0]
    handle = ctypes.c_uint64.from_address(base + table[0] + 8 * client).value
    if not handle or not _function(library, 'b3CanSubmitCommand', [H], INT)(handle):
        return None
    if _function(library, 'b3GetNumBodies', [H], INT)(handle) != pybullet.getNumBodies(physicsClientId=client):
        return None
    joints = _function(library, 'b3GetNumJoints', [H, INT], INT)(handle, body)
    if joints != pybullet.getNumJoints(body, physicsClientId=client):
        return None
    return handle


_call_u64, _call_i32, _call_void = foreign_call(types.uint64), foreign_call(types.int32), foreign_call(types.void)

# the C functions the kernels call, in the order of the address array they are handed
FUNCTIONS = (('pybullet', 'b3RequestActualStateCommandInit'), ('pybullet', 'b3SubmitClientCommandAndWaitStatus'),
             ('pybullet', 'b3GetStatusType'), ('pybullet', 'b3JointControlCommandInit2'),
             ('pybullet', 'b3JointControlSetDesiredForceTorque'), ('pybullet', 'b3InitStepSimulationCommand'),
             ('pybullet', 'b3InitRequestContactPointInformation'), ('pybullet', 'b3SetContactFilterBodyA'),
             ('pybullet', 'b3SetContactFilterBodyB'), ('pybullet', 'b3GetContactPointInformation'),
             ('libc', 'memcpy'), ('libc', 'clock_gettime'),
             ('pybullet', 'b3RequestActualStateCommandComputeForwardKinematics'), ('pybullet', 'b3GetLinkState'),
             ('pybullet', 'b3RequestActualStateCommandComputeLinkVelocity'))
(STATE_INIT, SUBMIT, STATUS_TYPE, TORQUE_INIT, SET_TORQUE, STEP_INIT, CONTACT_INIT, FILTER_A, FILTER_B,
 CONTACT_INFORMATION, MEMCPY, CLOCK_GETTIME, COMPUTE_FORWARD_KINEMATICS, GET_LINK_STATE,
 COMPUTE_LINK_VELOCITY) = range(len(FUNCTIONS))

# struct b3LinkState, 33 doubles: the CoM's world position and orientation (x, y, z, w), the
# inertial frame in the link's, the link frame's world position and orientation, the CoM's
# velocities (not asked for here), an AABB; a row of ``link_states``
LINK_STATE_DOUBLES = 33
# where its fields start: the link frame's position (3) and orientation (x, y, z, w), the
# velocities asked with computeLinkVelocity (linear 3, angular 3); the kernels read them there
FRAME_POSITION_AT, FRAME_ORIENTATION_AT, LINEAR_VELOCITY_AT, ANGULAR_VELOCITY_AT = 14, 17, 21, 24
LINK_COM_POSITION = slice(0, 3)
LINK_FRAME_POSITION = slice(FRAME_POSITION_AT, FRAME_POSITION_AT + 3)
LINK_FRAME_ORIENTATION = slice(FRAME_ORIENTATION_AT, FRAME_ORIENTATION_AT + 4)
CLOCK_MONOTONIC = 1
TORQUE_CONTROL = int(pybullet.TORQUE_CONTROL)


def function_addresses():
    """The addresses of FUNCTIONS in this process (uint64)."""
    libraries = {'pybullet': _library()[0], 'libc': ctypes.CDLL(None)}
    return np.array([ctypes.cast(getattr(libraries[lib], name), ctypes.c_void_p).value for lib, name in FUNCTIONS],
                    dtype=np.uint64)


# the kernel's float sums and scalars (``sums``), and the rows of its integer data (``ids``)
TIME, DT, STEP_SECONDS, FZ, FZ_X, FZ_Y, FOOT_FORCES = 0, 1, 2, 3, 4, 5, 6   # FOOT_FORCES: one per foot
AT_LIMIT = 8
SUMS = 9
HANDLE, BODY, PLANE = 0, 1, 2
# the call of numpy's tanh loop (``tanh_call``): the loop, its context and auxdata, the addresses
# of its data pointers (the ratio in, the smoothed speed out), of its length and of its strides
TANH_LOOP, TANH_CONTEXT, TANH_AUXDATA, TANH_DATA, TANH_DIMENSIONS, TANH_STRIDES = range(6)


@numba.njit(cache=True, nogil=True)
def read_state(functions, ids, positions, speeds, indices, q, v):
    """The joints' positions (rad) and speeds (rad/s) now, into q and v (``indices``: the joints'
    places in the state's q and qdot); OK or FAILED."""
    handle = np.uint64(ids[HANDLE])
    status = _call_u64(functions[SUBMIT], (handle, _call_u64(functions[STATE_INIT], (handle, np.int32(ids[BODY])))))
    if _call_i32(functions[STATUS_TYPE], (status,)) != ACTUAL_STATE_UPDATE_COMPLETED:
        return FAILED
    for i in range(q.shape[0]):
        q[i] = positions[indices[0, i]]
        v[i] = speeds[indices[1, i]]
    return OK


@numba.njit(cache=True, nogil=True)
def _state_request(functions, ids, option):
    """The robot's state requested with one option on (``option``: the index in FUNCTIONS of the
    request's setter, COMPUTE_FORWARD_KINEMATICS or COMPUTE_LINK_VELOCITY), as pybullet's link
    state queries send it: the status's handle, or 0 if the request did not complete."""
    handle = np.uint64(ids[HANDLE])
    command = _call_u64(functions[STATE_INIT], (handle, np.int32(ids[BODY])))
    _call_i32(functions[option], (command, np.int32(1)))
    status = _call_u64(functions[SUBMIT], (handle, command))
    if _call_i32(functions[STATUS_TYPE], (status,)) != ACTUAL_STATE_UPDATE_COMPLETED:
        return np.uint64(0)
    return status


@numba.njit(cache=True, nogil=True)
def link_states(functions, ids, links, rows):
    """pybullet.getLinkStates(links, computeForwardKinematics=1) into ``rows`` (one struct
    b3LinkState a row): the same request and the same b3GetLinkState per link; OK or FAILED."""
    handle = np.uint64(ids[HANDLE])
    status = _state_request(functions, ids, COMPUTE_FORWARD_KINEMATICS)
    if status == 0:
        return FAILED
    for k in range(links.shape[0]):
        address = np.uint64(rows.ctypes.data + k * LINK_STATE_DOUBLES * 8)
        if _call_i32(functions[GET_LINK_STATE], (handle, status, np.int32(links[k]), address)) != 1:
            return FAILED
    return OK


@numba.njit(cache=True, nogil=True)
def rotation_into(x, y, z, w, out, at):
    """The row-major rotation matrix of the (x, y, z, w) quaternion into out[at:at + 9], with the
    operations of Bullet's btMatrix3x3::setRotation, which pybullet.getMatrixFromQuaternion runs:
    the same bits."""
    s = 2.0 / (x * x + y * y + z * z + w * w)
    xs, ys, zs = x * s, y * s, z * s
    wx, wy, wz = w * xs, w * ys, w * zs
    xx, xy, xz = x * xs, x * ys, x * zs
    yy, yz, zz = y * ys, y * zs, z * zs
    out[at], out[at + 1], out[at + 2] = 1.0 - (yy + zz), xy - wz, xz + wy
    out[at + 3], out[at + 4], out[at + 5] = xy + wz, 1.0 - (xx + zz), yz - wx
    out[at + 6], out[at + 7], out[at + 8] = xz - wy, yz + wx, 1.0 - (xx + yy)


@numba.njit(cache=True, nogil=True)
def _transposed_product(rotation, x0, x1, x2, i):
    """Element i of R^T x, R the row-major (9,) ``rotation``: the sum numpy's matmul makes of a
    3x3 matrix's transpose and a vector (from zero, in the rows' order, no fused multiply-add)."""
    total = 0.0
    total += rotation[i] * x0
    total += rotation[3 + i] * x1
    total += rotation[6 + i] * x2
    return total


@numba.njit(cache=True, nogil=True)
def imu_cycle_end(functions, ids, link, row, last_velocity, up_gravity, dt, bias, rotation, specific_force, gyro):
    """world.py's IMU at a cycle's end: the IMU link's state with its velocities
    (pybullet.getLinkState, computeLinkVelocity=1) into ``row`` (a b3LinkState); its frame's
    rotation (9,) row-major; the specific force (m/s^2, the link's axes) from the change of its
    linear velocity (m/s, world) over ``dt`` s since ``last_velocity`` (then set to it) plus
    ``up_gravity``; the gyro (rad/s, the link's axes) plus ``bias``. OK or FAILED."""
    handle = np.uint64(ids[HANDLE])
    status = _state_request(functions, ids, COMPUTE_LINK_VELOCITY)
    if status == 0:
        return FAILED
    if _call_i32(functions[GET_LINK_STATE], (handle, status, np.int32(link), np.uint64(row.ctypes.data))) != 1:
        return FAILED
    q, v, w = FRAME_ORIENTATION_AT, LINEAR_VELOCITY_AT, ANGULAR_VELOCITY_AT
    rotation_into(row[q], row[q + 1], row[q + 2], row[q + 3], rotation, 0)
    a0 = (row[v] - last_velocity[0]) / dt + up_gravity[0]
    a1 = (row[v + 1] - last_velocity[1]) / dt + up_gravity[1]
    a2 = (row[v + 2] - last_velocity[2]) / dt + up_gravity[2]
    for i in range(3):
        last_velocity[i] = row[v + i]
    for i in range(3):
        specific_force[i] = _transposed_product(rotation, a0, a1, a2, i)
        gyro[i] = _transposed_product(rotation, row[w], row[w + 1], row[w + 2], i) + bias[i]
    return OK


@numba.njit(cache=True, nogil=True)
def truth_floats(functions, ids, links, rows, positions, speeds, soles, info, contacts, contact_row, time,
                 pressure, out):
    """The floats of ground_truth.pack_truth_sample of world.py's TruthSample, into ``out``: the
    links' states requested (``link_states``), then the time, the base's frame and twist, every
    link's CoM (the base's first), the soles' frames (``soles``: the left's link, the right's),
    the last substep's contacts (the kernel's buffer, ``contact_row``'s columns) and the cycle's
    three pressure sums. Their count, or FAILED."""
    if link_states(functions, ids, links, rows) != OK:
        return FAILED
    out[0] = time
    for i in range(3):
        out[1 + i] = positions[i]
    rotation_into(positions[3], positions[4], positions[5], positions[6], out, 4)
    for i in range(6):
        out[13 + i] = speeds[i]
    n = 19
    for i in range(3):
        out[n + i] = positions[i]
    n += 3
    for k in range(links.shape[0]):
        for i in range(3):
            out[n + i] = rows[k, i]
        n += 3
    p, q = FRAME_POSITION_AT, FRAME_ORIENTATION_AT
    for side in range(soles.shape[0]):
        link = soles[side]
        for i in range(3):
            out[n + i] = rows[link, p + i]
        rotation_into(rows[link, q], rows[link, q + 1], rows[link, q + 2], rows[link, q + 3], out, n + 3)
        n += 12
    count = info.view(np.int32)[0]
    for j in range(count):
        for c in range(contact_row.shape[0]):
            out[n + c] = contacts[j, contact_row[c]]
        n += contact_row.shape[0]
    for i in range(3):
        out[n + i] = pressure[i]
    return n + 3


@numba.njit(cache=True, nogil=True)
def _seconds(functions, clock):
    _call_i32(functions[CLOCK_GETTIME], (np.int32(CLOCK_MONOTONIC), np.uint64(clock.ctypes.data)))
    return clock[0] + 1e-9 * clock[1]


@numba.njit(cache=True, nogil=True)
def _add_contacts(functions, ids, info, floats, ints, foot_of_link, sums):
    """The ground's push of this step added to the sums (fz N, fz x, fz y N m, fz per foot), in
    the order and with the operations of world.py's ``_add_pressure``."""
    handle = np.uint64(ids[HANDLE])
    command = _call_u64(functions[CONTACT_INIT], (handle,))
    _call_void(functions[FILTER_A], (command, np.int32(ids[BODY])))
    _call_void(functions[FILTER_B], (command, np.int32(ids[PLANE])))
    status = _call_u64(functions[SUBMIT], (handle, command))
    if _call_i32(functions[STATUS_TYPE], (status,)) != CONTACT_POINT_INFORMATION_COMPLETED:
        return FAILED
    _call_void(functions[CONTACT_INFORMATION], (handle, np.uint64(info.ctypes.data)))
    count = info.view(np.int32)[0]
    if count > floats.shape[0]:
        return TOO_MANY_CONTACTS
    _call_u64(functions[MEMCPY], (np.uint64(floats.ctypes.data), info[1], np.uint64(count * CONTACT_BYTES)))
    fz, mx, my = sums[FZ], sums[FZ_X], sums[FZ_Y]
    for j in range(count):
        force = floats[j, CONTACT_NORMAL_FORCE]
        fz += force
        mx += force * floats[j, CONTACT_POSITION_ON_B]
        my += force * floats[j, CONTACT_POSITION_ON_B + 1]
        link = ints[j, CONTACT_LINK_A] + 1
        if 0 <= link < foot_of_link.shape[0] and foot_of_link[link] >= 0:
            sums[FOOT_FORCES + foot_of_link[link]] += force
    sums[FZ], sums[FZ_X], sums[FZ_Y] = fz, mx, my
    return OK


@numba.njit(cache=True, nogil=True)
def smooth_speeds(tanh_call, v, coulomb_speed, ratio):
    """tanh(v / coulomb_speed) into the array ``tanh_call`` writes (see _tanh_loop), through
    ``ratio``, the array it reads: numpy's own loop, so the bits of servo.py's np.tanh."""
    for i in range(v.shape[0]):
        ratio[i] = v[i] / coulomb_speed[i]
    if _call_i32(tanh_call[TANH_LOOP], (tanh_call[TANH_CONTEXT], tanh_call[TANH_DATA], tanh_call[TANH_DIMENSIONS],
                                         tanh_call[TANH_STRIDES], tanh_call[TANH_AUXDATA])) != 0:
        return FAILED
    return OK


@numba.njit(cache=True, nogil=True)
def substeps(functions, ids, tanh_call, params, state, constants, peaks, torque, coulomb_speed, q, v, ratio,
             smoothed, indices, positions, speeds, clock, info, floats, ints, foot_of_link, sums, steps):
    """Up to ``steps`` substeps from the joints' state q, v (rad, rad/s), each: the firmware's
    torques (firmware_kernel.py, with numpy's own tanh of the speed over the smoothing speed),
    commanded; the step (its wall seconds added to sums[STEP_SECONDS], sums[TIME] advanced by
    sums[DT]); the ground's push added to the sums; the joints' state after it into q and v.
    Stops after a substep that left servos at the overload margin (their count in
    sums[AT_LIMIT]): the caller's overload timers act before the next. Returns the substeps
    done, or FAILED / TOO_MANY_CONTACTS (that substep's sums not added)."""
    handle = np.uint64(ids[HANDLE])
    for done in range(steps):
        if smooth_speeds(tanh_call, v, coulomb_speed, ratio) != OK:
            return FAILED
        at_limit = firmware_period(params, state, constants, q, v, smoothed, peaks, torque)
        sums[AT_LIMIT] = at_limit
        command = _call_u64(functions[TORQUE_INIT], (handle, np.int32(ids[BODY]), np.int32(TORQUE_CONTROL)))
        for i in range(torque.shape[0]):
            _call_i32(functions[SET_TORQUE], (command, np.int32(indices[1, i]), torque[i]))
        status = _call_u64(functions[SUBMIT], (handle, command))
        if _call_i32(functions[STATUS_TYPE], (status,)) != DESIRED_STATE_RECEIVED_COMPLETED:
            return FAILED
        start = _seconds(functions, clock)
        status = _call_u64(functions[SUBMIT], (handle, _call_u64(functions[STEP_INIT], (handle,))))
        sums[STEP_SECONDS] += _seconds(functions, clock) - start
        if _call_i32(functions[STATUS_TYPE], (status,)) != STEP_FORWARD_SIMULATION_COMPLETED:
            return FAILED
        sums[TIME] += sums[DT]
        result = _add_contacts(functions, ids, info, floats, ints, foot_of_link, sums)
        if result != OK:
            return result
        if read_state(functions, ids, positions, speeds, indices, q, v) != OK:
            return FAILED
        if at_limit:
            return done + 1
    return steps


def _tanh_loop(ratio, smoothed):
    """numpy's float64 tanh loop (its ufunc loop API, ufunc._get_strided_loop), set to map
    ``ratio`` into ``smoothed``: (the capsule that keeps it alive, the call's uint64 array, the
    arrays its addresses point at)."""
    _, capsule = np.tanh._resolve_dtypes_and_context((np.dtype(np.float64), None))
    np.tanh._get_strided_loop(capsule, fixed_strides=(8, 8))
    pointer = ctypes.pythonapi.PyCapsule_GetPointer
    pointer.argtypes, pointer.restype = [ctypes.py_object, ctypes.c_char_p], ctypes.c_void_p
    loop, context, auxdata = (ctypes.c_uint64 * 3).from_address(pointer(capsule, b'numpy_1.24_ufunc_call_info'))
    data = np.array([ratio.ctypes.data, smoothed.ctypes.data], dtype=np.uint64)
    dimensions = np.array([ratio.shape[0]], dtype=np.int64)
    strides = np.array([8, 8], dtype=np.int64)
    call = np.array([loop, context, auxdata, data.ctypes.data, dimensions.ctypes.data, strides.ctypes.data],
                    dtype=np.uint64)
    return capsule, call, (data, dimensions, strides)


class CompiledSubsteps:
    """A world's substeps through the C API. ``joint_ids`` in the servos' order; ``feet``
    {side: link index} in the order of the kernel's foot sums; ``soles`` {'left', 'right': the
    sole link's index}."""

    def __init__(self, client, handle, body, plane, joint_ids, feet, soles):
        infos = [pybullet.getJointInfo(body, j, physicsClientId=client) for j in joint_ids]
        # each joint's place in the state's q, and in its qdot (and the torques)
        self.indices = np.array([[info[3] for info in infos], [info[4] for info in infos]], dtype=np.int64)
        library = _library()[0]
        state_init = _function(library, 'b3RequestActualStateCommandInit', [H, INT], H)
        submit = _function(library, 'b3SubmitClientCommandAndWaitStatus', [H, H], H)
        status = submit(handle, state_init(handle, body))
        if _function(library, 'b3GetStatusType', [H], INT)(status) != ACTUAL_STATE_UPDATE_COMPLETED:
            raise RuntimeError('PyBullet C API: the state request did not complete')
        rows = ctypes.POINTER(ctypes.c_double)
        q_rows, u_rows, counts = rows(), rows(), (ctypes.c_int(), ctypes.c_int())
        _function(library, 'b3GetStatusActualState', [H, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p,
                                                     ctypes.c_void_p, ctypes.POINTER(rows), ctypes.POINTER(rows),
                                                     ctypes.c_void_p], INT)(
            status, None, ctypes.byref(counts[0]), ctypes.byref(counts[1]), None, ctypes.byref(q_rows),
            ctypes.byref(u_rows), None)
        # the client's copy of the last state (PhysicsDirect's cached state: one place for the
        # client's life, refreshed by each state request)
        self.positions = np.ctypeslib.as_array(q_rows, (counts[0].value,))
        self.speeds = np.ctypeslib.as_array(u_rows, (counts[1].value,))
        self.ids = np.array([handle, body, plane], dtype=np.int64)
        self.functions = function_addresses()
        self.clock = np.zeros(2, dtype=np.int64)
        self.info = np.zeros(2, dtype=np.uint64)             # struct b3ContactInformation
        self.contacts = np.zeros((CONTACT_CAPACITY, CONTACT_BYTES // 8))
        self.contact_ints = self.contacts.view(np.int32)
        links = pybullet.getNumJoints(body, physicsClientId=client)
        self.links = np.arange(links, dtype=np.int64)   # every link but the base, as getNumJoints counts them
        self._link_rows = np.zeros((links, LINK_STATE_DOUBLES))
        self.foot_of_link = np.full(links + 1, -1, dtype=np.int64)   # link index + 1 -> place in the foot sums
        for place, link in enumerate(feet.values()):
            self.foot_of_link[link + 1] = place
        count = len(joint_ids)
        self.q, self.v = np.zeros(count), np.zeros(count)   # the joints' state between substeps
        self.ratio, self.smoothed = np.zeros(count), np.zeros(count)
        self._tanh = _tanh_loop(self.ratio, self.smoothed)
        self.sums = np.zeros(SUMS)
        self.soles = np.array([soles['left'], soles['right']], dtype=np.int64)
        # the cycle end's IMU: its link's state, rotation (row-major), specific force and gyro
        self.imu_row = np.zeros(LINK_STATE_DOUBLES)
        self.imu_rotation, self.specific_force, self.gyro = np.zeros(9), np.zeros(3), np.zeros(3)
        # a packed TruthSample's floats: at most its size with every contact point the buffer holds
        self._truth = np.zeros(1 + 12 + 6 + 3 * (links + 1) + 24 + len(CONTACT_ROW) * CONTACT_CAPACITY + 3)

    # each kernel's arguments, written once: the calls below and ``precompile`` pass the same
    def _substeps_arguments(self, bank_arrays, steps):
        return (self.functions, self.ids, self._tanh[1], *bank_arrays, self.q, self.v, self.ratio, self.smoothed,
                self.indices, self.positions, self.speeds, self.clock, self.info, self.contacts, self.contact_ints,
                self.foot_of_link, self.sums, steps)

    def _read_state_arguments(self):
        return self.functions, self.ids, self.positions, self.speeds, self.indices, self.q, self.v

    def _link_states_arguments(self):
        return self.functions, self.ids, self.links, self._link_rows

    def _imu_arguments(self, link, last_velocity, up_gravity, dt, bias):
        return (self.functions, self.ids, link, self.imu_row, last_velocity, up_gravity, dt, bias, self.imu_rotation,
                self.specific_force, self.gyro)

    def _truth_arguments(self, time, pressure):
        return (self.functions, self.ids, self.links, self._link_rows, self.positions, self.speeds, self.soles,
                self.info, self.contacts, CONTACT_ROW, time, pressure, self._truth)

    def precompile(self, bank_arrays, imu_link, last_velocity, up_gravity, dt, bias):
        """Every kernel a cycle calls, compiled (or loaded from the disk cache) for the arguments
        the world passes, none of them called: the world's own arrays for ``bank_arrays`` (the
        servos' ``kernel_arrays``), ``imu_link``, ``last_velocity``, ``up_gravity``, ``bias`` and
        the cycle's ``dt`` (s)."""
        precompile(substeps, *self._substeps_arguments(bank_arrays, 1))
        precompile(read_state, *self._read_state_arguments())
        precompile(link_states, *self._link_states_arguments())
        precompile(imu_cycle_end, *self._imu_arguments(imu_link, last_velocity, up_gravity, dt, bias))
        precompile(truth_floats, *self._truth_arguments(0.0, (0.0, 0.0, 0.0)))

    def joint_states(self):
        """The joints' state now into ``q``, ``v`` (rad, rad/s)."""
        if read_state(*self._read_state_arguments()) != OK:
            raise RuntimeError('PyBullet C API: the state request did not complete')

    def run(self, bank_arrays, steps):
        """Up to ``steps`` substeps from ``q``, ``v`` (the kernel ``substeps``, with ``sums``):
        the substeps done."""
        done = substeps(*self._substeps_arguments(bank_arrays, steps))
        if done == TOO_MANY_CONTACTS:
            raise RuntimeError('PyBullet C API: more than %d contact points in one step' % CONTACT_CAPACITY)
        if done < 0:
            raise RuntimeError('PyBullet C API: a command of the substep did not complete')
        return done

    def last_contacts(self):
        """The last substep's robot-ground contacts: [(the robot's link index, the 15 values of a
        CONTACT_ROW as a tuple)], in the order the step reported them."""
        count = int(self.info.view(np.int32)[0])
        rows = self.contacts[:count].take(CONTACT_ROW, axis=1).tolist()
        return list(zip(self.contact_ints[:count, CONTACT_LINK_A].tolist(), map(tuple, rows)))

    def link_states(self):
        """pybullet.getLinkStates of every link (``links``), forward kinematics computed, as an
        array, a struct b3LinkState a row (LINK_*: the fields; the same array each call, refilled);
        the same values to the bit."""
        if link_states(*self._link_states_arguments()) != OK:
            raise RuntimeError('PyBullet C API: the link state request did not complete')
        return self._link_rows

    def imu_cycle_end(self, link, last_velocity, up_gravity, dt, bias):
        """The kernel ``imu_cycle_end`` into ``imu_row``, ``imu_rotation``, ``specific_force`` and
        ``gyro`` (``last_velocity`` set to the link's linear velocity now)."""
        if imu_cycle_end(*self._imu_arguments(link, last_velocity, up_gravity, dt, bias)) != OK:
            raise RuntimeError("PyBullet C API: the IMU link's state request did not complete")

    def truth_floats(self, time, pressure):
        """The floats of a packed TruthSample (ground_truth.pack_truth_sample) at ``time`` with the
        cycle's pressure sums (a tuple of three), the contacts the last substep left in the
        kernel's buffer: a view of this object's buffer, refilled each call."""
        count = truth_floats(*self._truth_arguments(time, pressure))
        if count < 0:
            raise RuntimeError('PyBullet C API: the link state request did not complete')
        return self._truth[:count]

    def contact_links(self):
        """The robot's link index of each contact the last substep left in the buffer, in order."""
        return self.contact_ints[:int(self.info.view(np.int32)[0]), CONTACT_LINK_A].tolist()
