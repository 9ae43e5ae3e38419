"""The six nodes as real processes over real DDS topics, driven through the ``pelea`` CLI."""

from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from compiler import compile_file
from compiler.output import write_outputs
from pelea_py.report.story import tell
from tests.conftest import IPC, model_path
from tests.system import alive, private_domain_id, session_env


def _index_of(names: list[str], name: str, start: int = 0) -> int:
    return names.index(name, start)


def test_nominal_session_performs_every_plan_action_once_in_order(run):
    session = run("rehabilitation", "--timeout", "120")
    assert session.wait() == 0, session.output()
    (plan,) = session.plans()
    planned = [s["name"] for s in plan["steps"]]
    assert session.dispatched() == planned
    results = session.bodies("/pelea/action_result")
    assert [r["step"]["name"] for r in results] == planned
    assert {r["status"] for r in results} == {"succeeded"}
    assert session.bodies("/pelea/status")[-1]["outcome"] == "goal-reached"
    output = session.output()
    assert f"by {plan['engine']} in" in output and "GOAL REACHED" in output
    lines = output.splitlines()
    last_ok = max(i for i, line in enumerate(lines) if "   ok " in line)
    assert last_ok < next(i for i, line in enumerate(lines) if "GOAL REACHED" in line)  # the verdict comes last
    # The report and the console count from the same moment: the first action starts at the same second.
    first = tell(session.records()).spans[0]
    report_time = first.start - tell(session.records()).start
    console = re.search(rf"\[\s*([\d.]+)s\] -> \({first.action}\b", output)
    assert console and abs(float(console.group(1)) - report_time) < 0.05, (report_time, output)


@pytest.mark.parametrize(
    ("slow_action", "island", "restoration_action"),
    [("go-to-training-area", 1, "greet-patient"), ("correct-pose", 2, "execute-pose")],
)
def test_patient_left_injected_from_the_cli_is_recovered(run, slow_action, island, restoration_action):
    session = run("rehabilitation", "--timeout", "120", "--set", f"sim_robot.delay_once={slow_action}=8")
    session.wait_for_dispatch(slow_action)
    injected = session.cli("inject", "patient-left", "p1")
    assert injected.returncode == 0, injected.stderr
    assert session.wait() == 0, session.output()

    statuses = [s["message"] for s in session.bodies("/pelea/status") if s["replans"]]
    assert any("exogenous event (patient-left p1)" in m and "+(patient-left p1)" in m for m in statuses)
    first, recovery = session.plans()[0], session.plans()[-1]
    names = [s["name"] for s in recovery["steps"]]
    assert names[:3] == ["search-patient", f"restore-island-{island}", restoration_action]
    dispatched = session.dispatched()
    at = _index_of(dispatched, "search-patient")
    assert dispatched[at : at + 3] == names[:3]
    assert len(session.plans()) == 2 and first["plan_id"] < recovery["plan_id"]
    assert session.bodies("/pelea/status")[-1]["outcome"] == "goal-reached"
    _every_published_plan_is_valid_from_its_request(session)


def _every_published_plan_is_valid_from_its_request(session) -> None:
    """Checked by unified-planning's validator, independent of the planner that made the plans."""
    from pelea_py.core.codec import from_dict
    from pelea_py.core.payloads import StateSnapshot, state_of
    from pelea_py.core.task import Task
    from pelea_py.planners.up_engines import is_valid, plan_from_steps

    compiled = session.trace_path().parent / "compiled"
    task = Task.from_files(compiled / "domain.pddl", compiled / "problem.pddl")
    requests = {r["request_id"]: r for r in session.bodies("/pelea/replan_request")}
    for plan in session.plans():
        state = state_of(from_dict(StateSnapshot, requests[plan["request_id"]]["state"]))
        problem = task.problem_from(state)
        steps = tuple((s["name"], tuple(s["args"])) for s in plan["steps"])
        assert is_valid(problem, plan_from_steps(problem, steps)), plan


def test_the_classical_target_runs_with_the_same_catalogue_and_recovers(run):
    """The counters the classical target adds are the compiler's: the robot never sees n0 … n3."""
    session = run("rehabilitation", "--target", "classical", "--timeout", "120",
                  "--set", "sim_robot.delay_once=correct-pose=8")
    session.wait_for_dispatch("correct-pose")
    assert session.cli("inject", "patient-left", "p1").returncode == 0
    assert session.wait() == 0, session.output()
    recovery = session.plans()[-1]["steps"]
    assert [s["name"] for s in recovery[:3]] == ["search-patient", "restore-island-2", "execute-pose"]
    assert any(arg.startswith("n") for s in recovery for arg in s["args"])  # counters in the plan ...
    told = [c for command in session.bodies("/robot/command") for c in command["commands"]]
    assert {"command": "perform-pose", "args": ["e1"]} in told
    assert all(not arg.startswith("n") or arg == "nao" for c in told for arg in c["args"])  # ... not to the robot
    statuses = session.bodies("/pelea/status")
    assert statuses[-1]["outcome"] == "goal-reached" and statuses[-1]["replans"] == 1


def _compiled_blocks_game(tmp_path):
    out = tmp_path / "blocks-game"
    write_outputs(out, compile_file(model_path("blocks-game")).files)
    return out / "domain.pddl", out / "problem.pddl"


@pytest.mark.parametrize(
    "pair",
    [
        ("gripper/domain.pddl", "gripper/prob01.pddl"),
        ("logistics00/domain.pddl", "logistics00/probLOGISTICS-4-0.pddl"),
        ("blocks/domain.pddl", "blocks/probBLOCKS-4-0.pddl"),
        "blocks-game",
    ],
    ids=["gripper", "logistics", "blocks", "blocks-game"],
)
def test_any_pddl_pair_runs_with_the_identity_catalogue(run, tmp_path, pair):
    domain, problem = _compiled_blocks_game(tmp_path) if pair == "blocks-game" else (IPC / pair[0], IPC / pair[1])
    session = run("--domain", str(domain), "--problem", str(problem), "--timeout", "120",
                  "--set", "sim_robot.command_duration=0.0")
    assert session.wait() == 0, session.output()
    (plan,) = session.plans()
    assert session.dispatched() == [s["name"] for s in plan["steps"]]
    assert session.bodies("/pelea/status")[-1]["outcome"] == "goal-reached"


def test_a_failed_command_leads_to_a_replan_and_still_the_goal(run):
    session = run("rehabilitation", "--timeout", "120", "--set", "sim_robot.fail_once=correct-pose")
    assert session.wait() == 0, session.output()
    failed = [r for r in session.bodies("/pelea/action_result") if r["status"] == "failed"]
    assert [r["step"]["name"] for r in failed] == ["correct-pose"]
    replans = [s["message"] for s in session.bodies("/pelea/status") if s["phase"] == "planning" and s["replans"]]
    assert any("(correct-pose nao e1 p1) failed" in m for m in replans)
    assert session.bodies("/pelea/status")[-1]["outcome"] == "goal-reached"


def test_an_action_time_out_leads_to_a_replan_and_still_the_goal(run):
    session = run("rehabilitation", "--timeout", "120", "--set", "execution.action_timeout=1.5",
                  "--set", "sim_robot.delay_once=identify-patient=3")
    assert session.wait() == 0, session.output()
    timed_out = [r for r in session.bodies("/pelea/action_result") if r["status"] == "timeout"]
    # the robot is still busy with the slow run, so a fast re-dispatch may time out once more
    assert timed_out and {r["step"]["name"] for r in timed_out} == {"identify-patient"}
    assert any("timeout" in s["message"] for s in session.bodies("/pelea/status") if s["phase"] == "planning")
    assert session.bodies("/pelea/status")[-1]["outcome"] == "goal-reached"


def test_an_action_that_outlives_its_time_is_abandoned_not_done_twice(run):
    """The coin's insertion takes longer than its time: monitoring replans and sends it again. The
    robot used to finish the first one as well: three coins in for a plan of two, the purse short."""
    shop = Path(__file__).resolve().parent / "fixtures" / "shop"
    session = run("--domain", str(shop / "domain.pddl"), "--problem", str(shop / "problem.pddl"), "--timeout", "120",
                  "--set", "execution.action_timeout=1.5", "--set", "sim_robot.delay_once=insert-coin=3")
    assert session.wait() == 0, session.output()
    results = session.bodies("/pelea/action_result")
    assert [r["status"] for r in results if r["step"]["name"] == "insert-coin"][0] == "timeout"
    assert "abandoned: monitoring stopped waiting for it" in session.output()
    memory = session.trace_path().parent / "memory" / "sim_robot.jsonl"
    worlds = [json.loads(line)["set"]["world"] for line in memory.read_text().splitlines()
              if "world" in json.loads(line).get("set", {})]
    values = {tuple(v["fluent"]): v["value"] for v in worlds[-1]["values"]}
    assert values == {("coins-inserted",): 2, ("money",): 8}  # the robot's own world: each coin once


def test_an_unreachable_goal_ends_with_no_plan_and_leaves_no_process(run):
    session = run("--domain", str(IPC / "gripper" / "domain.pddl"), "--problem", str(IPC.parent / "unreachable-gripper.pddl"),
                  "--timeout", "120")
    session.wait_for(lambda: session.node_pids(), 30, "the nodes to start")
    pids = session.node_pids()
    assert session.wait() == 1
    assert "FINISHED: no-plan" in session.output()
    assert session.output().count("none satisfies the goal") == 1  # the planner's words on why, said once
    assert not [name for name, pid in pids.items() if alive(pid)]


def test_ctrl_c_stops_every_node_within_two_seconds(run):
    session = run("rehabilitation", "--timeout", "120", "--set", "sim_robot.delay_once=greet-patient=30")
    session.wait_for_dispatch("greet-patient")
    pids = session.node_pids()
    assert len(pids) == 6
    started = time.monotonic()
    session.process.send_signal(signal.SIGINT)
    assert session.wait(timeout=10) == 130
    stopped = time.monotonic() - started
    assert not [name for name, pid in pids.items() if alive(pid)]
    assert stopped < 2.5, f"took {stopped:.2f} s"
    assert not (session.runs / "current-run.json").exists()


def test_inject_rejects_bad_events_and_status_and_echo_show_the_session(run):
    session = run("rehabilitation", "--timeout", "120", "--set", "sim_robot.delay_once=greet-patient=15")
    session.wait_for_dispatch("greet-patient")
    unknown = session.cli("inject", "patient-fell", "p1")
    assert unknown.returncode == 2
    assert ("unknown event 'patient-fell' for use case 'rehabilitation' (events: patient-left); nothing published"
            in unknown.stderr)
    arity = session.cli("inject", "patient-left")
    assert arity.returncode == 2 and "takes 1 argument(s) (p), got 0" in arity.stderr
    stranger = session.cli("inject", "patient-left", "bob")
    assert stranger.returncode == 2 and "'bob' is not an object" in stranger.stderr

    status = session.cli("status")
    assert status.returncode == 0 and "phase=executing" in status.stdout and "next: (greet-patient nao p1)" in status.stdout
    assert " step=3 " in status.stdout  # the step as the plan is printed: detect, identify, greet
    echo = session.cli("echo", "/robot/sensors", "--count", "1", "--timeout", "10")
    assert echo.returncode == 0 and "person-tracker/in-zone" in echo.stdout
    # `pelea echo ... | head -1`: the reader closes the pipe once it has its line; echo ends quietly
    piped = subprocess.Popen([sys.executable, "-m", "pelea_py.cli", "echo", "/robot/sensors", "--timeout", "60"],
                             env=session.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    assert piped.stdout.readline()
    piped.stdout.close()
    _, said = piped.communicate(timeout=60)
    assert (piped.returncode, said) == (0, b"")

    assert session.wait() == 0, session.output()
    assert session.bodies("/robot/events") == []


def test_inject_without_a_running_session_says_so(tmp_path):
    import subprocess
    import sys

    from tests.system import session_env

    result = subprocess.run([sys.executable, "-m", "pelea_py.cli", "inject", "patient-left", "p1"],
                            env=session_env(tmp_path / "runs", 1), capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and "no running session found" in result.stderr


_UNCHECKED_LAUNCH = """
import sys
from pathlib import Path
from pelea_py.app.launcher import pddl_config
from pelea_py.app.session import run_session
domain, problem, catalogue, runs = map(Path, sys.argv[1:])
config = pddl_config(domain, problem, runs)
config.high_to_low = catalogue  # a launcher of one's own, past the checks pelea run makes,
config.usecase = None  # and without a use case for highToLow to check the catalogue against at start-up
sys.exit(run_session(config, runs, timeout=120))
"""


def test_a_step_the_catalogue_cannot_translate_ends_the_session_at_once(tmp_path):
    """A fault that fails the same way every time is rejected: exit 5 with the reason, no replanning loop."""
    strict = tmp_path / "strict.yaml"
    strict.write_text("format: 1\ndefault: none\nactions: {}\n")
    runs = tmp_path / "runs"
    result = subprocess.run(
        [sys.executable, "-c", _UNCHECKED_LAUNCH, str(IPC / "gripper/domain.pddl"), str(IPC / "gripper/prob01.pddl"),
         str(strict), str(runs)],
        env=session_env(runs, private_domain_id()), capture_output=True, text=True, timeout=180,
    )
    assert result.returncode == 5, result.stdout + result.stderr
    assert "FINISHED: rejected" in result.stdout and "no highToLow mapping for action" in result.stdout
    assert "REPLAN" not in result.stdout
