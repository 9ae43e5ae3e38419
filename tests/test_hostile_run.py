"""What a hostile machine does to a running session: a full disk, a killed launcher, a stopped node."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

from tests.system import alive


def _mount_tmpfs(folder: Path, megabytes: int) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    if os.geteuid() != 0 or shutil.which("mount") is None:
        pytest.skip("a small disk of its own needs root's mount (a tmpfs)")
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={megabytes}m", "tmpfs", str(folder)],
                          capture_output=True, text=True, timeout=30)
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {done.stderr.strip()}")


def _fill(folder: Path) -> None:
    chunk = b"\0" * (256 * 1024)
    with open(folder / "filler", "wb") as out:
        try:
            while True:
                out.write(chunk)
                out.flush()
        except OSError:
            pass


def test_a_full_disk_stops_the_session_in_one_line(run, tmp_path):
    """A 2 MB tmpfs as --runs-dir filled after the first dispatch: OSError ENOSPC in the observer's flush
    was a traceback, no goal, rc 1."""
    disk = tmp_path / "s0" / "runs"
    _mount_tmpfs(disk, 32)
    try:
        session = run("rehabilitation", "--set", "sim_robot.command_duration=0.3")
        session.wait_for_dispatch("detect-patient", timeout=90)
        pids = session.node_pids()
        _fill(disk)
        code = session.wait(timeout=90)
        output = session.output()
        assert code == 6, output
        failed = [line for line in output.splitlines() if line.startswith("FAILED")]
        assert len(failed) == 1 and "cannot write the trace" in failed[0] and "session is stopped" in failed[0]
        assert "Traceback" not in output
        assert pids and not any(alive(pid) for pid in pids.values())  # every node stopped
    finally:
        subprocess.run(["umount", "-l", str(disk)], capture_output=True, timeout=30)


def _domain_ports(domain_id: int) -> list[str]:
    from pelea_py.ros.shared_memory import DOMAIN_GAIN, PORT_BASE

    low = PORT_BASE + DOMAIN_GAIN * domain_id
    return sorted(name for name in os.listdir("/dev/shm") if name.startswith("fastrtps_port")
                  and low <= int(name[len("fastrtps_port"):].split("_")[0]) < low + DOMAIN_GAIN)


def test_a_normal_run_leaves_no_shared_memory_of_its_participants(run, tmp_path):
    """Fast DDS's port files (/dev/shm/fastrtps_port*, sem.*_mutex) were left after normal runs: a port
    no reader holds any more (no lock file beside it), which the clean-up never looked at. Such a port
    of the run's domain is removed; another domain's, perhaps another user's live ROS, is not."""
    from pelea_py.ros.shared_memory import DOMAIN_GAIN, PORT_BASE

    session = run("blocks-game", "--set", "sim_robot.command_duration=0.05")
    domain = int(session.env["ROS_DOMAIN_ID"])
    other_domain = (domain + 50) % 100 + 1
    leftovers = [Path(f"/dev/shm/fastrtps_port{PORT_BASE + DOMAIN_GAIN * domain + 201}"),
                 Path(f"/dev/shm/sem.fastrtps_port{PORT_BASE + DOMAIN_GAIN * domain + 201}_mutex")]
    foreign = Path(f"/dev/shm/fastrtps_port{PORT_BASE + DOMAIN_GAIN * other_domain + 203}")
    try:
        for path in [*leftovers, foreign]:
            path.write_bytes(b"\0" * 4096)
            os.utime(path, (0, 0))  # long dead
        assert session.wait(timeout=120) == 0, session.output()
        assert _domain_ports(domain) == [] and not any(path.exists() for path in leftovers)
        assert foreign.exists()
    finally:
        for path in [*leftovers, foreign]:
            path.unlink(missing_ok=True)


def test_a_port_is_readerless_only_without_its_lock_and_only_in_its_domain(tmp_path):
    from pelea_py.ros.shared_memory import readerless_ports

    names = ["fastrtps_port17911", "sem.fastrtps_port17911_mutex",  # domain 42, no lock: dead
             "fastrtps_port17913", "fastrtps_port17913_el",  # a reader holds it (or held it: clean_stale's)
             "fastrtps_port17915",  # young: a reader may be making it now
             "fastrtps_port18161"]  # domain 43
    for name in names:
        (tmp_path / name).write_bytes(b"")
        if name != "fastrtps_port17915":
            os.utime(tmp_path / name, (0, 0))
    found = sorted(p.name for p in readerless_ports(42, tmp_path))
    assert found == ["fastrtps_port17911", "sem.fastrtps_port17911_mutex"]


def test_a_port_a_live_writer_still_maps_is_kept(tmp_path):
    """Removed while the bench's probe still wrote to it, a port came back as a new file for the next
    session's robot, and the probe's events went into the old one: the next 30 events were never heard."""
    import mmap

    from pelea_py.ros.shared_memory import readerless_ports

    port = tmp_path / "fastrtps_port17911"
    port.write_bytes(b"\0" * 4096)
    os.utime(port, (0, 0))
    with open(port, "r+b") as handle, mmap.mmap(handle.fileno(), 4096) as mapping:
        mapping[0] = 1  # this process writes to it, as a Fast DDS writer does
        os.utime(port, (0, 0))
        assert readerless_ports(42, tmp_path) == []
    os.utime(port, (0, 0))  # its writes made it new: long dead again, and now mapped by no one
    assert readerless_ports(42, tmp_path) == [port]


def _in_domain(name: str, domain_id: int) -> bool:
    from pelea_py.ros.shared_memory import DOMAIN_GAIN, PORT_BASE

    port = int(name.removeprefix("sem.fastrtps_port").split("_")[0])
    return PORT_BASE + DOMAIN_GAIN * domain_id <= port < PORT_BASE + DOMAIN_GAIN * (domain_id + 1)


def test_a_killed_launcher_leaves_no_node_no_file_and_no_shared_memory(run):
    """A SIGSTOPped node outlived its launcher's SIGKILL (it died only on SIGCONT); the launcher's
    current-run.json and an empty tmp/ folder were left behind."""
    import signal
    import time

    session = run("rehabilitation", "--set", "sim_robot.command_duration=0.5")
    session.wait_for_dispatch("detect-patient", timeout=90)
    pids = session.node_pids()
    run_dir = session.trace_path().parent
    assert (run_dir / "tmp").is_dir() and (session.runs / "current-run.json").exists()
    os.kill(pids["execution"], signal.SIGSTOP)
    os.kill(session.process.pid, signal.SIGKILL)
    session.process.wait(timeout=10)
    deadline = time.monotonic() + 60  # generous: a busy machine (make test-loaded)
    while time.monotonic() < deadline and any(alive(pid) for pid in pids.values()):
        time.sleep(0.1)
    assert not any(alive(pid) for pid in pids.values()), {n: p for n, p in pids.items() if alive(p)}
    domain = int(session.env["ROS_DOMAIN_ID"])

    def tidied() -> bool:  # the reaper's last steps: the run's file, its tmp/, its shared memory
        return not (session.runs / "current-run.json").exists() and not (run_dir / "tmp").exists() \
            and _domain_ports(domain) == []

    while time.monotonic() < deadline and not tidied():
        time.sleep(0.1)
    assert not (session.runs / "current-run.json").exists()
    assert not (run_dir / "tmp").exists()
    assert _domain_ports(int(session.env["ROS_DOMAIN_ID"])) == []


def test_two_runs_on_one_domain_say_each_other_is_another_run_never_an_attack(tmp_path):
    """The terminal timeline listed another run's real traffic as 'rejected … wrong MAC' (the report
    counted it apart): both now say the other run is there, once, and reach their goals."""
    import sys

    from pelea_py.report.story import read_trace, tell
    from tests.system import private_domain_id, session_env

    domain = private_domain_id()
    processes = []
    try:
        for name in ("a", "b"):
            env = session_env(tmp_path / name / "runs", domain)
            out = open(tmp_path / f"{name}.out", "wb")
            processes.append((subprocess.Popen(
                [sys.executable, "-m", "pelea_py.cli", "run", "rehabilitation", "--set", "sim_robot.command_duration=0.2"],
                env=env, stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, start_new_session=True), out))
        for process, out in processes:
            assert process.wait(timeout=180) == 0, (tmp_path / f"{Path(out.name).stem}.out").read_text()
    finally:
        for process, out in processes:
            if process.poll() is None:
                os.killpg(process.pid, 9)
                process.wait(timeout=10)
            out.close()
    for name in ("a", "b"):
        output = (tmp_path / f"{name}.out").read_text()
        assert "rejected a message" not in output, output
        assert output.count("another run is on this ROS domain") == 1, output
        (trace,) = (tmp_path / name / "runs").glob("*/trace.jsonl")
        story = tell(read_trace(trace))
        assert story.other_runs > 0 and story.rejected_count == 0
