"""CountedSetting: applied by the first block in, restored by the last one out, also
when a block raises."""

from __future__ import annotations

import pytest

from mjcrash.counted import CountedSetting


def test_first_in_applies_last_out_restores_even_on_error():
    state = {"value": "original"}
    calls: list[str] = []

    def apply():
        calls.append("apply")
        saved, state["value"] = state["value"], "held"
        return saved

    def restore(saved):
        calls.append("restore")
        state["value"] = saved

    setting = CountedSetting(apply, restore)
    with setting.held():
        assert state["value"] == "held"
        with setting.held():
            assert state["value"] == "held"
        assert state["value"] == "held", "the inner block restored under the outer one"
    assert state["value"] == "original" and calls == ["apply", "restore"], calls
    with pytest.raises(RuntimeError), setting.held():
        raise RuntimeError("a failing block")
    assert state["value"] == "original", "a block that raised left the setting applied"
    assert calls == ["apply", "restore"] * 2, calls
