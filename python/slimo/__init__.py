"""slimo: hybrid sliding-mode position control from Python (docs/python.md).

design() and sil() run the `slimo design` and `slimo sil` commands in this process: each
keyword argument is the flag of the same name (underscores for dashes: i_max is --i-max), so
that a call means what the command line means and returns what `--json` prints. A refused
input raises ValueError with the command's message.
"""

import json
import warnings

from . import _slimo
from ._slimo import ParameterSet, read_parameter_file, write_parameter_file

__all__ = ["design", "sil", "SilRun", "identify", "commission", "NotIdentified",
           "ExperimentFailed", "ParameterSet", "read_parameter_file", "write_parameter_file",
           "read_candump"]


class NotIdentified(ValueError):
    """The experiment's data do not determine the plant (exit status 5): the message says what
    to change."""


class ExperimentFailed(RuntimeError):
    """The identification experiment (or commissioning's step) faulted (exit status 3)."""


def _pole(p):
    """A pole as --poles writes it: -80, or -80+80j for a complex pair."""
    if isinstance(p, complex):
        return f"{p.real!r}{p.imag:+}j"
    return str(p)


def _flag_words(name, value):
    """The command-line words of one keyword argument: --flag=value, so that a negative
    value (--poles=-80) is not read as a flag."""
    flag = "--" + name.replace("_", "-")
    if value is None or value is False:
        return []
    if value is True:
        return [flag]
    if name == "poles" and not isinstance(value, str):
        return [f"{flag}={','.join(_pole(p) for p in value)}"]
    if name == "gains" and isinstance(value, dict):
        return [f"{flag}={','.join(f'{k}={v!r}' for k, v in value.items())}"]
    if isinstance(value, dict):  # set={"J": 2.0}: --set J=2.0, once per entry
        return [f"{flag}={k}={v!r}" for k, v in value.items()]
    if isinstance(value, (list, tuple)):  # a repeatable flag: torque_step=["0.1:0.5", ...]
        return [f"{flag}={v}" for v in value]
    return [f"{flag}={value!r}" if isinstance(value, float) else f"{flag}={value}"]


def _command_line(options):
    return [w for name, value in options.items() for w in _flag_words(name, value)]


def _failure(run):
    return json.loads(run["stderr"].strip().splitlines()[-1])["message"]


def _run(command, options, trace=False, positional=()):
    """The command's result: its --json output; ValueError for bad input."""
    run = _slimo.run_command(command, [*positional, "--json", *_command_line(options)], trace)
    if run["status"] == 2:
        raise ValueError(_failure(run))
    if run["status"] == 5:
        raise NotIdentified(_failure(run))
    if not run["stdout"].strip():  # a verdict with no result: the experiment faulted
        raise ExperimentFailed(_failure(run))
    return json.loads(run["stdout"]), run


def design(**options):
    """`slimo design --json` with these flags, as a dict (units="si": the SI keys).

    Example: design(plant="two-mass", poles=[-148 + 74j, -148 + 148j], i_max="2.5A").
    """
    return _run("design", options)[0]


class SilRun:
    """A SIL run: result (the dict `slimo sil --json` prints), status (its exit status: 0
    settled or not_settled, 3 faulted or aborted, 4 not_settled with require_settled=True)
    and trace (the --trace columns as NumPy arrays by name, in the run's units; None when not
    asked for)."""

    def __init__(self, result, status, trace):
        self.result = result
        self.status = status
        self.trace = trace

    def __getitem__(self, key):
        return self.result[key]

    def __repr__(self):
        return f"<slimo.SilRun {self.result.get('outcome')}, status {self.status}>"


def sil(trace=True, **options):
    """`slimo sil --json` with these flags (duration, mode, plant, step, units, ...).

    trace=True keeps the trace in memory, column by column as --trace writes it.
    """
    result, run = _run("sil", options, trace)
    return SilRun(result, run["status"], run["trace"] if trace else None)


def identify(log=None, **options):
    """`slimo identify --json`: the axis' mechanics from the drive's experiment, on the
    simulated axis (sil=True, plant=..., set={...}, friction=..., torque=...), on a drive's own
    axis (bus="slcan:tcp:HOST:PORT", kind="rigid", params=SET.toml) or from a candump log
    (log=PATH, kind="rigid"). Raises NotIdentified when the data do not
    determine the plant, ExperimentFailed when the experiment faulted (docs/identification.md).
    """
    return _run("identify", options, positional=() if log is None else (str(log),))[0]


def commission(**options):
    """`slimo commission --json` (sil=True, ..., or bus=B, kind=... for a drive's own axis):
    identify, design, download, verification step; the report's "verdict" is commissioned,
    mismatch or faulted."""
    return _run("commission", options)[0]


def read_candump(path, node=1):
    """A candump log decoded by the built-in definitions: {message: {"time_s": array, signal:
    array, ...}} in physical values. Frames no definition has and unreadable lines are left
    out, with a warning that counts them."""
    messages, unknown, rejected = _slimo.decode_candump(path, node)
    if unknown or rejected:
        warnings.warn(f"{path}: {unknown} unknown frames and {rejected} unreadable lines left "
                      "out (slimo decode lists them)")
    return messages
