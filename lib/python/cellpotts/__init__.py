"""cellpotts: cellular Potts simulations of migrating cells and the analysis of cell trajectories.

The analysis (MSD in every convention, classic and modified Fürth fits with a bootstrap over
tracks, the optimal interval, speeds, polarization statistics, per-cell fits and permutation
tests) and the simulations (any tissue model from a file; the model kinds with their own
bindings), from Python. Every computation is the C++ library's: the numbers are those of
`cellpotts analyze` and `cellpotts run` for the same input.

    import cellpotts
    tracks, report = cellpotts.read_trackmate_xml("tracks.xml")
    result = cellpotts.analyze(tracks, bootstrap=200)
    result["modified"].S, result["ci"]["S"], result["dt_opt"]

Errors raise cellpotts.AnalysisError / cellpotts.ConfigError (both ValueError) and
cellpotts.IOError (an OSError), with the library's messages. See docs/python.md.
"""
from . import _core
from ._core import AnalysisError, ConfigError, IOError, Model, TrackSet  # noqa: F401  (used below)

# Every public name of the compiled part: the analysis, tissue models, and what kinds of model
# with bindings of their own add (lib/python/bindings.hpp).
globals().update({name: value for name, value in vars(_core).items() if not name.startswith("_")})
__version__ = _core.__version__


def tracks_from_dataframe(df, id="track_id", t="t", pos=("x", "y"), polarization=None, sort=True, dims=0, dt=0.0):
    """A TrackSet from a pandas DataFrame (or any mapping of column name to array).

    `pos` names 1 to 3 position columns, `polarization` optionally the columns of a
    per-frame polarization vector. Rows are grouped by `id`; within a track they are sorted
    by time when `sort` (a repeated time is an error naming the track).
    """
    import numpy as np

    def column(name):
        try:
            values = df[name]
        except (KeyError, IndexError) as e:
            raise ConfigError(f"no column '{name}' in the data frame") from e
        return np.asarray(values)

    ids = column(id)
    positions = np.column_stack([column(c).astype(float) for c in pos])
    pol = None if polarization is None else np.column_stack([column(c).astype(float) for c in polarization])
    return TrackSet([str(i) for i in ids.tolist()], column(t).astype(float), positions, pol, sort, dims, dt)


TrackSet.from_dataframe = staticmethod(tracks_from_dataframe)


# ----- a value of the wrong type is the library's ConfigError, naming what is allowed ----------
# pybind11 refuses arguments of the wrong type with its own TypeError ("incompatible function
# arguments") before any C++ runs; every entry point of the module turns it into ConfigError
# with the function's name, what it takes (parameter names and types) and what it was given.
def _typed(function, name):
    import functools

    @functools.wraps(function)
    def call(*args, **kwargs):
        try:
            return function(*args, **kwargs)
        except TypeError as e:
            text = str(e)
            if "incompatible function arguments" not in text and "incompatible constructor arguments" not in text:
                raise
            allowed = text.split("supported:", 1)[-1].split("Invoked with:", 1)[0].strip()
            given = text.split("Invoked with:", 1)[-1].strip() if "Invoked with:" in text else "?"
            raise ConfigError(f"{name}: an argument of the wrong type (given: {given}); allowed: {allowed}") from None

    return call


def _type_checked_module():
    import inspect

    here = globals()
    for name, value in vars(_core).items():
        if name.startswith("_"):
            continue
        if inspect.isclass(value) and not issubclass(value, BaseException):
            for attr, raw in list(vars(value).items()):
                if attr.startswith("__") and attr != "__init__":
                    continue
                if isinstance(raw, staticmethod):
                    setattr(value, attr, staticmethod(_typed(raw.__func__, f"{name}.{attr}")))
                elif type(raw).__name__ == "instancemethod" or inspect.isbuiltin(raw):
                    setattr(value, attr, _typed(raw, f"{name}.{attr}" if attr != "__init__" else name))
        elif inspect.isbuiltin(value):
            here[name] = _typed(value, name)


_type_checked_module()

__all__ = [name for name in dir() if not name.startswith("_")]


def _toml_value(v):
    import math

    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if hasattr(v, "tolist"):  # numpy scalars and arrays
        return _toml_value(v.tolist())
    raise ConfigError(f"Model.from_dict: a value of type {type(v).__name__} has no TOML form")


def _to_toml(d):
    """A dict as a TOML model file: tables for dicts, arrays of tables for lists of dicts."""
    lines = []
    for table, body in d.items():
        if isinstance(body, dict):
            lines.append(f"[{table}]")
            lines += [f"{k} = {_toml_value(v)}" for k, v in body.items()]
            lines.append("")
        elif isinstance(body, (list, tuple)) and all(isinstance(x, dict) for x in body):
            for item in body:
                lines.append(f"[[{table}]]")
                lines += [f"{k} = {_toml_value(v)}" for k, v in item.items()]
                lines.append("")
        else:
            raise ConfigError(f"Model.from_dict: '{table}' must be a table (dict) or a list of tables")
    return "\n".join(lines) + "\n"


def _model_from_dict(d, set=()):
    """A Model from a dict laid out as a model file (docs/models.md): {"model": {...},
    "potts": {...}, "cell_types": [{...}, ...], "contact": {...}, "initializers": [{...}], ...}.
    Checked exactly as a file is (the messages name the keys)."""
    return Model(toml=_to_toml(d), set=list(set))


def _model_to_dict(self):
    """The model resolved, as the dict from_dict takes (every key with its value): edit and
    rebuild, e.g. d = m.to_dict(); d["field"]["uptake"] = [...]; Model.from_dict(d)."""
    import tomllib

    return tomllib.loads(self.toml)


Model.from_dict = staticmethod(_model_from_dict)
Model.to_toml_text = staticmethod(_to_toml)
Model.to_dict = _model_to_dict


class _Stop:
    """Returned by a steppable to end Model.run early (CompuCell3D's self.stop_simulation())."""

    def __repr__(self):
        return "cellpotts.Model.STOP"


class every:
    """A steppable's trigger: after every MCS that is a multiple of `period` (CompuCell3D's
    frequency; the C++ driver's run::every). A bare int in Model.run means every(int)."""

    def __init__(self, period):
        if isinstance(period, bool) or not isinstance(period, int) or period < 1:
            raise ConfigError(f"Model.run: a steppable's every = {period!r} is not allowed: an integer >= 1 (MCS between calls)")
        self.period = period

    def next_after(self, now):
        return now + self.period - now % self.period

    def fires(self, t):
        return t % self.period == 0

    def __repr__(self):
        return f"cellpotts.every({self.period})"


class at:
    """A steppable's trigger: after the given MCS (run::at)."""

    def __init__(self, *times):
        for t in times:
            if isinstance(t, bool) or not isinstance(t, int) or t < 1:
                raise ConfigError(f"at: time {t!r} is not allowed: an integer >= 1 (an MCS count after a step)")
        if not times:
            raise ConfigError("at: no time given")
        self.times = sorted(set(times))

    def next_after(self, now):
        return next((t for t in self.times if t > now), None)

    def fires(self, t):
        return t in self.times

    def __repr__(self):
        return f"cellpotts.at({', '.join(map(str, self.times))})"


class after:
    """A steppable's trigger: after every MCS later than `mcs` (run::after)."""

    def __init__(self, mcs):
        if isinstance(mcs, bool) or not isinstance(mcs, int) or mcs < 0:
            raise ConfigError(f"after: mcs = {mcs!r} is not allowed: an integer >= 0")
        self.mcs = mcs

    def next_after(self, now):
        return max(now, self.mcs) + 1

    def fires(self, t):
        return t > self.mcs

    def __repr__(self):
        return f"cellpotts.after({self.mcs})"


def stop_when(predicate):
    """A steppable that ends Model.run at the first MCS where predicate(model) is true
    (run::stop_when; CompuCell3D's self.stop_simulation() in a steppable of frequency 1)."""
    if not callable(predicate):
        raise ConfigError("stop_when: the predicate is not callable")
    return (every(1), lambda m: Model.STOP if predicate(m) else None)


def _trigger(t):
    if isinstance(t, (every, at, after)):
        return t
    if isinstance(t, int) and not isinstance(t, bool):
        return every(t)
    raise ConfigError(f"Model.run: a steppable's trigger {t!r} is not allowed: an integer >= 1, every(k), at(t, ...) or after(t)")


def _model_run(self, mcs, *steppables):
    """Advance by `mcs` MCS, calling each steppable `(trigger, function)` as `function(model)`
    after every MCS at which its trigger fires — an int k or every(k) (CompuCell3D's frequency),
    at(t1, t2, ...), after(t) — in the order given; stop_when(predicate) is a steppable too. A
    steppable that returns `Model.STOP` ends the run there (the later steppables of that MCS are
    not called). Between calls the engine runs in C++ without Python. Returns the MCS reached."""
    if isinstance(mcs, bool) or not isinstance(mcs, int) or mcs < 0:
        raise ConfigError(f"Model.run: mcs = {mcs!r} is not allowed: an integer >= 0")
    plan = []
    for s in steppables:
        if not (isinstance(s, tuple) and len(s) == 2 and callable(s[1])):
            raise ConfigError(f"Model.run: a steppable is (trigger, function), not {s!r}")
        plan.append((_trigger(s[0]), s[1]))
    end = self.mcs + mcs
    while self.mcs < end:
        now = self.mcs
        due = [n for n in (t.next_after(now) for t, _ in plan) if n is not None]
        nxt = min(due + [end])
        self.step(nxt - now)
        for trigger, function in plan:
            if trigger.fires(self.mcs) and function(self) is Model.STOP:
                return self.mcs
    return self.mcs


Model.run = _model_run
Model.STOP = _Stop()

__all__ += ["every", "at", "after", "stop_when"]
