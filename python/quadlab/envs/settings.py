"""Pickling an env by its settings: an env pickles as the arguments it was made with, and
unpickles as a fresh env made from them (call `reset()` before stepping it), so it can be
sent to a subprocess (`gymnasium.vector.AsyncVectorEnv`, multiprocessing). The running
simulation itself does not travel: MuJoCo's state and the controller's memory stay behind.
"""
from typing import Any


class PickledBySettings:
    """Mixin: `self._settings` (a dict of the constructor's keyword arguments, set by the
    constructor) is what pickles."""

    _settings: dict

    def __getstate__(self) -> dict:
        return {"settings": dict(self._settings)}

    def __setstate__(self, state: dict) -> Any:
        self.__init__(**state["settings"])
