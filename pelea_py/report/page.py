"""``pelea report RUN -o page.html``: one self-contained page of a session, for the therapist first —
how it ended, the flow with the path the session took, each event's recovery in words — and below,
for engineers, the timeline, every step, the plans, the planner's reasons and refused messages.

The run folder holds what the page needs: ``trace.jsonl``, and in ``compiled/`` the model as it was
run and its ``usecase.yaml`` (a PDDL pair's run has neither model nor islands: the page then shows no
flow and tells recoveries without islands).
"""

from __future__ import annotations

from html import escape
from pathlib import Path

from compiler.reader import read_model
from pelea_py.core.usecase import UseCaseInfo
from pelea_py.errors import PeleaError
from pelea_py.report import drawing
from pelea_py.report.story import Story, recoveries_told, timeline_svg

OUTCOME_WORDS = {"goal-reached": "reached its goal", "no-plan": "stopped: no plan reaches the goal from there",
                 "gave-up": "gave up", "rejected": "was refused"}


def report_html(run_dir: Path, story: Story) -> str:
    """The page of the session told by ``story``, with the run folder's model and use case if it has them."""
    info = _info(run_dir)  # read once: the words, the path and the flow all come from it
    start = story.start or 0.0
    told = recoveries_told(story, info or UseCaseInfo.plain(""))
    try:
        path = path_taken(run_dir, story, info)
    except (PeleaError, OSError, ValueError):
        path = []  # a model that cannot be read: the flow says why below
    words = "".join(f"<li>{t - start:.2f} s: {escape(text)}"
                    + (f'<br><span class="pddl">planner: {escape(why)}</span>' if why else "") + "</li>"
                    for t, text, why in told) or "<li>no event: the session ran as planned</li>"
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>pelea-py session {escape(run_dir.name)}</title>
<style>body{{font:14px/1.45 system-ui,sans-serif;margin:24px;color:#1d2430}}table{{border-collapse:collapse}}
td,th{{padding:2px 10px;border-bottom:1px solid #e6e9ee;text-align:left}}code{{font-size:12px}}
.outcome{{font-weight:bold}} .pddl{{color:#6b7687;font-size:12px}} .flow{{overflow-x:auto}}
.engineers{{margin-top:32px;border-top:2px solid #e6e9ee}}{_visited_style(path)}</style></head><body>
<h1>Session {escape(run_dir.name)}</h1>
<p class="outcome">{escape(_outcome(story))}</p>
{_flow(run_dir, path)}
<h2>What happened</h2><ul class="told">{words}</ul>
<h2>Timeline</h2>
{timeline_svg(story)}
<h2>Every step</h2>
<table><tr><th>at</th><th>step</th><th>result</th><th>took</th></tr>{_steps(story)}</table>
<section class="engineers"><h2>For engineers</h2>
{_engineers(story)}
</section>
</body></html>
"""


def told_in_words(story: Story, run_dir: Path | None) -> list[tuple[float, str, str]]:
    """Each event's recovery in words, from the run folder's use case: (time, sentence, planner's reason).
    A run without one (a PDDL pair's) tells its events as they came."""
    info = _info(run_dir) if run_dir else None
    return recoveries_told(story, info or UseCaseInfo.plain(""))


def _info(run_dir: Path) -> UseCaseInfo | None:
    manifest = run_dir / "compiled" / "usecase.yaml"
    try:
        return UseCaseInfo.load(manifest) if manifest.is_file() else None
    except (OSError, ValueError, KeyError, TypeError):
        return None


def _outcome(story: Story) -> str:
    if story.outcome is None:
        return "The session has no outcome in its trace (it was stopped, or is still going)."
    _, outcome, message = story.outcome
    said = OUTCOME_WORDS.get(outcome, outcome.replace("-", " "))
    return f"The session {said}" + (f": {message}" if message and outcome != "goal-reached" else ".")


def path_taken(run_dir: Path, story: Story, info: UseCaseInfo | None) -> list[str]:
    """The states the session went through, in order, and each event where it came (⚡ ...)."""
    model = run_dir / "compiled" / "model.xml"
    if not model.is_file():
        return []
    use_case = read_model(model)
    into = {a.name: a.target for a in use_case.actions if a.target}
    into.update({i.restorer: i.restoration_point for i in (info.islands if info else ()) if i.restoration_point})
    moments = [(s.end, into.get(s.action, "")) for s in story.spans if s.status == "succeeded" and s.end is not None]
    moments += [(t, f"⚡ {event}") for t, event in story.events]
    path = [use_case.start] if use_case.start else []
    for _, place in sorted(moments, key=lambda m: m[0]):
        if place and (not path or path[-1] != place):
            path.append(place)
    return path


def _flow(run_dir: Path, path: list[str]) -> str:
    model = run_dir / "compiled" / "model.xml"
    if not model.is_file():
        return ""
    try:
        picture = drawing.svg(drawing.panels(model)[:1])
    except (PeleaError, OSError, ValueError) as error:
        return f"<p>The flow cannot be drawn: {escape(str(error))}</p>"
    said = " → ".join(escape(p) for p in path)
    return (f'<h2>The flow, and the path the session took</h2><div class="flow">{picture}</div>'
            f'<p class="path">{said}</p>')


def _visited_style(path: list[str]) -> str:
    """The states the session went through, outlined in green on the flow."""
    states = {p for p in path if not p.startswith("⚡")}
    return "".join(f' .flow rect[data-key="state:{escape(s)}"]{{stroke:#2e7d32;stroke-width:3;fill:#e8f5e9}}'
                   for s in sorted(states))


def _steps(story: Story) -> str:
    start = story.start or 0.0
    return "".join(f"<tr><td>{s.start - start:.2f} s</td><td><code>{escape(s.text)}</code></td>"
                   f"<td>{escape(s.status)}</td><td>{'' if s.end is None else f'{s.end - s.start:.2f} s'}</td></tr>"
                   for s in story.spans)


def _engineers(story: Story) -> str:
    start = story.start or 0.0
    events = "".join(f"<li>{t - start:.2f} s: ⚡ {escape(e)}</li>" for t, e in story.events) or "<li>none</li>"
    replans = "".join(f"<li>{t - start:.2f} s: {escape(r)}</li>" for t, r in story.replans) or "<li>none</li>"
    restarts = "".join(f"<li>{t - start:.2f} s: {escape(r)}</li>" for t, r in story.restarts) or "<li>none</li>"
    plans = "".join(f"<li>plan {pid} ({escape(engine)}): {len(steps)} steps<br><code>"
                    f"{escape(' · '.join(steps))}</code></li>" for _, pid, steps, engine in story.plans)
    by_reason: dict[tuple[str, str], int] = {}
    for _, topic, why in story.rejected:
        by_reason[(topic, why)] = by_reason.get((topic, why), 0) + 1
    rejected = "".join(f"<li>{count} on <code>{escape(topic)}</code>: {escape(why)}</li>"
                       for (topic, why), count in sorted(by_reason.items(), key=lambda item: -item[1])[:50]) or "<li>none</li>"
    if story.rejected_more:
        rejected += f"<li>{story.rejected_more} more, not listed (a flood)</li>"
    outcome = (f"{escape(story.outcome[1])}: {escape(story.outcome[2])}" if story.outcome else "none")
    return (f"<p>Outcome as monitoring said it: {outcome}</p>"
            f"<h3>Exogenous events</h3><ul>{events}</ul><h3>Replans and why</h3><ul>{replans}</ul>"
            f"<h3>Nodes that died and were restarted</h3><ul>{restarts}</ul><h3>Plans</h3><ul>{plans}</ul>"
            "<h3>Rejected messages (not the session's: a stranger's, forged, replayed or unreadable)</h3>"
            f"<ul>{rejected}</ul><p>Messages of other runs on the same ROS domain, ignored: {story.other_runs}.</p>")
