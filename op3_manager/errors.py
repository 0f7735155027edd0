"""The errors op3_manager raises on purpose, and who catches them.

- ``CommandRefused``: a module (or the controller) will not do what a command asks; the
  message says why. The controller catches it where it delivers a command: a STATUS_ERROR on
  /robotis/status, the reason in the reply. Anything else a command handler raises is a fault
  of that module, reported as such, never as a polite refusal.
- ``PlanningError``: a goal the footstep planner refuses (a CommandRefused).
- ``ConfigError``: a configuration value that cannot be used, naming its file and key; raised
  at start-up.
- ``ControlTableError``: a read or write the servos' control table cannot take.
"""


class Op3Error(Exception):
    """The base of op3_manager's own errors."""


class CommandRefused(Op3Error):
    """A command that will not be carried out; the message is the reason."""


class PlanningError(CommandRefused):
    """A goal the planner refuses; the message says why."""


class ConfigError(Op3Error):
    """A configuration file or value that cannot be used."""


class ControlTableError(Op3Error):
    """A control-table access the servos would refuse."""
