"""The ownership handshake as a state machine, without a bus or modules."""
from op3_manager.framework.ownership import NONE, Ownership


def machine(timeout=0.05):
    return Ownership(['j1', 'j2'], ['a', 'b', 'nav'], jointless=['nav'], cycle=0.01, timeout=timeout)


def test_the_hands_change_once_the_losing_module_stops():
    o, stopped, running = machine(), [], {'a': True}
    o.request({'j1': 'a', 'j2': 'a'}, stopped.append, explicitly='a')
    handover = o.advance(lambda n: False)
    assert handover.enabled == ['a'] and o.owner == {'j1': 'a', 'j2': 'a'}
    o.request({'j1': 'b', 'j2': 'a'}, stopped.append)
    assert stopped == ['a']
    assert o.advance(lambda n: running.get(n, False)) is None and o.owner['j1'] == 'a'   # a still runs: wait
    running['a'] = False
    handover = o.advance(lambda n: running.get(n, False))
    assert handover.owner == {'j1': 'b', 'j2': 'a'} and handover.enabled == ['b'] and handover.disabled == []
    assert handover.overdue == [] and o.enabled == {'a', 'b'}


def test_a_module_that_keeps_running_is_overdue_after_the_timeout():
    o = machine(timeout=0.03)
    o.request({'j1': 'a', 'j2': 'a'}, lambda n: None)
    o.advance(lambda n: False)
    o.request({'j1': 'b', 'j2': 'b'}, lambda n: None)
    results = [o.advance(lambda n: n == 'a') for _ in range(5)]
    waited = [r is None for r in results].index(False)
    assert waited == 3 and results[waited].overdue == ['a'] and results[waited].disabled == ['a']


def test_a_take_over_changes_hands_at_once_and_a_jointless_module_stays_enabled_by_name():
    o, stopped = machine(), []
    o.request({'j1': NONE, 'j2': NONE}, stopped.append, explicitly='nav')
    o.request({'j1': 'a', 'j2': 'a'}, stopped.append, explicitly='a')
    o.advance(lambda n: False)
    handover, losing = o.take_over('b', ['j1', 'j2'], stopped.append)
    assert losing == ['a'] and stopped == ['a'] and handover.disabled == ['a'] and handover.enabled == ['b']
    assert o.enabled == {'b', 'nav'}
    o.release_all(stopped.append)
    handover = o.advance(lambda n: False)
    assert o.owner == {'j1': NONE, 'j2': NONE} and o.enabled == set() and sorted(handover.disabled) == ['b', 'nav']


def test_a_failed_module_is_dropped_and_its_joints_freed():
    o = machine()
    o.request({'j1': 'a', 'j2': 'b'}, lambda n: None, explicitly='a')
    o.advance(lambda n: False)
    assert o.drop('a') == ['j1'] and o.owner['j1'] == NONE and 'a' not in o.enabled
