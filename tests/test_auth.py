"""The run's secret: owner-only from its first byte, refused when others could read it."""

from __future__ import annotations

import os
import stat

import pytest

from pelea_py.ros.seal import SecretError, make_secret, read_secret


def test_a_run_secret_is_owner_only_and_read_back(tmp_path):
    path = make_secret(tmp_path)
    assert stat.S_IMODE(path.stat().st_mode) == 0o600
    assert len(read_secret(path)) == 32
    (tmp_path / "other").mkdir()
    assert read_secret(make_secret(tmp_path / "other")) != read_secret(path)  # one per run


def test_a_secret_others_can_read_is_refused(tmp_path):
    path = make_secret(tmp_path)
    os.chmod(path, 0o644)
    with pytest.raises(SecretError, match="only you can read"):
        read_secret(path)


@pytest.mark.parametrize("text", ["", "zz" * 32, "ab" * 31])
def test_a_file_that_is_no_secret_is_refused(tmp_path, text):
    path = tmp_path / "secret"
    path.write_text(text)
    os.chmod(path, 0o600)
    with pytest.raises(SecretError, match="not a pelea run secret"):
        read_secret(path)


def test_a_missing_secret_says_so(tmp_path):
    with pytest.raises(SecretError, match="cannot be read"):
        read_secret(tmp_path / "secret")


def test_an_existing_secret_is_never_overwritten(tmp_path):
    make_secret(tmp_path)
    with pytest.raises(FileExistsError):
        make_secret(tmp_path)


def test_a_restored_guard_takes_the_latest_message_once_more_and_nothing_older():
    from pelea_py.ros.seal import AuthError, ReplayGuard

    before = ReplayGuard()
    for seq in (1, 2, 3):
        before.take("monitoring.1", "/pelea/status", seq)
    restarted = ReplayGuard()
    restarted.restore(before.state())
    with pytest.raises(AuthError, match="replayed"):
        restarted.take("monitoring.1", "/pelea/status", 2)
    restarted.take("monitoring.1", "/pelea/status", 3)  # the latched copy DDS hands a restarted reader
    with pytest.raises(AuthError, match="replayed"):
        restarted.take("monitoring.1", "/pelea/status", 3)
    restarted.take("monitoring.2", "/pelea/status", 1)  # another sender: its own numbers
