"""Who drives each joint: ROBOTIS' stop-and-wait handshake, as a small state machine.

A request names the new owner of every joint (a module or ``none``). The modules that lose
joints are told to stop at once; the joints change hands when none of them still runs, or after
``timeout`` seconds of cycles (then the ones still running are named as overdue). A take-over
(a safety stop) changes hands in the same cycle. The machine knows modules only by name and asks
two things of them through callables: ``stop(name)`` and ``is_running(name)``; it touches no bus
(the controller switches the servos' operating modes from the ``Handover`` it returns).
"""
from dataclasses import dataclass

NONE = 'none'


@dataclass(frozen=True)
class Handover:
    """A change of hands that has happened."""
    old_owner: dict          # joint -> module before
    owner: dict              # joint -> module now
    disabled: list           # modules no longer enabled, sorted by name
    enabled: list            # modules enabled now that were not, in the modules' order
    overdue: list            # modules that still ran when the wait ran out, sorted


class Ownership:
    def __init__(self, joints, modules, jointless=(), cycle=0.008, timeout=0.0):
        """``joints``: every joint; ``modules``: the module names in their order; ``jointless``:
        the ones that drive no joint (enabled only explicitly); ``cycle`` (s) and ``timeout``
        (s): the longest wait for the modules losing joints to stop."""
        self.joints = list(joints)
        self.modules = list(modules)
        self.jointless = set(jointless)
        self.cycle = float(cycle)
        self.timeout = float(timeout)
        self.owner = {j: NONE for j in self.joints}
        self.enabled = set()
        self.explicitly_enabled = set()
        self.pending = None           # (new owner, the modules losing joints, cycles waited)

    def planned(self):
        """The owners as they will be once the pending request (if any) is through."""
        return dict(self.pending[0] if self.pending else self.owner)

    def _losing(self, new_owner):
        return {self.owner[j] for j in self.joints if self.owner[j] != new_owner[j] and self.owner[j] != NONE}

    def request(self, new_owner, stop, explicitly=None):
        """Ask for ``new_owner`` (joint -> module); ``explicitly``: a module enabled by name."""
        if explicitly is not None:
            self.explicitly_enabled.add(explicitly)
        losing = self._losing(new_owner)
        for name in losing:
            stop(name)
        self.pending = (dict(new_owner), losing, 0)

    def release_all(self, stop):
        """Every joint to ``none``, and no module enabled by name any more."""
        self.explicitly_enabled.clear()
        self.request({j: NONE for j in self.joints}, stop)

    def take_over(self, module, joints, stop):
        """``module`` takes ``joints`` now: the modules losing them are told to stop and the
        hands change without waiting. Returns (the Handover, the modules that lost joints)."""
        new_owner = dict(self.owner)
        for joint in joints:
            new_owner[joint] = module
        losing = self._losing(new_owner)
        for name in losing:
            stop(name)
        self.explicitly_enabled.add(module)
        self.pending = (new_owner, set(), 0)   # nobody to wait for
        return self.advance(lambda name: False), sorted(losing)

    def advance(self, is_running):
        """One cycle of the handshake: the Handover once the hands change, else None."""
        if self.pending is None:
            return None
        new_owner, losing, waited = self.pending
        running = [n for n in losing if is_running(n)]
        if running and waited * self.cycle < self.timeout:
            self.pending = (new_owner, losing, waited + 1)
            return None
        self.pending = None
        old_owner, old_enabled = self.owner, set(self.enabled)
        self.owner = new_owner
        owning = {m for m in self.owner.values() if m != NONE}
        self.explicitly_enabled &= owning | self.jointless
        self.enabled = owning | self.explicitly_enabled
        return Handover(old_owner, dict(new_owner), sorted(old_enabled - self.enabled),
                        [n for n in self.modules if n in self.enabled - old_enabled], sorted(running))

    def drop(self, module):
        """A module that failed: no longer enabled, its joints to ``none`` at once. Returns them."""
        self.enabled.discard(module)
        self.explicitly_enabled.discard(module)
        freed = [joint for joint, owner in self.owner.items() if owner == module]
        for joint in freed:
            self.owner[joint] = NONE
        return freed
