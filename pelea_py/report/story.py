"""A session told from its trace: actions with their times, events, replans, the outcome.

The same records the trace holds (``{"t", "topic", "message"}``) come from a
finished run's ``trace.jsonl`` or, live, from the editor's own node; this module
turns them into what a person follows — the timeline strip of the editor, the
pictures and pages of ``pelea report`` — and reads a trace file safely (a
truncated last line, a malformed record or another session's message is left
out, never raised).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from html import escape
from pathlib import Path
from typing import Any

from compiler.vocabulary import is_bookkeeping
from pelea_py.core import topics
from pelea_py.core.recovery_words import told_recovery
from pelea_py.core.trace import is_real, refused, told_once
from pelea_py.core.usecase import UseCaseInfo

#: Refused records a report keeps as they are; the others of a flood are only counted.
KEPT_REFUSED = 5000
#: A trace line longer than this is no record of ours (refused messages are traced by size and digest).
MAX_LINE = 1024 * 1024


@dataclass
class Span:
    """One dispatched step, from its dispatch to its result (end None: still running)."""

    dispatch_id: str
    action: str
    args: list[str]
    start: float
    end: float | None = None
    status: str = "running"

    @property
    def text(self) -> str:
        return f"({' '.join([self.action, *self.args])})"


@dataclass
class Story:
    start: float | None = None
    spans: list[Span] = field(default_factory=list)
    events: list[tuple[float, str]] = field(default_factory=list)
    replans: list[tuple[float, str]] = field(default_factory=list)  # (t, reason)
    plans: list[tuple[float, int, list[str], str]] = field(default_factory=list)  # (t, id, steps, engine)
    outcome: tuple[float, str, str] | None = None  # (t, outcome, message)
    #: (t, topic, why) of every message the session's processes refused: a stranger's, forged,
    #: replayed or unreadable one. Shown as such, never as part of the session.
    rejected: list[tuple[float, str, str]] = field(default_factory=list)
    other_runs: int = 0  # messages of other sessions on the same domain, ignored
    rejected_more: int = 0  # refused messages beyond those the report keeps: counted, not listed

    @property
    def rejected_count(self) -> int:
        return len(self.rejected) + self.rejected_more
    restarts: list[tuple[float, str]] = field(default_factory=list)  # (t, which node died, how; restarted)

    @property
    def end(self) -> float:
        times = [s.end or s.start for s in self.spans] + [t for t, _ in self.events] + [t for t, *_ in self.plans]
        if self.outcome:
            times.append(self.outcome[0])
        return max(times, default=self.start or 0.0)


def read_trace(path: Path) -> list[dict[str, Any]]:
    """The records of a trace file, in order, read to its end line by line; unreadable lines are skipped.

    Memory stays bounded whatever fills the trace: the first :data:`KEPT_REFUSED` refused records
    are kept as they are (a flood: the first ones tell it), the others only counted, in a last
    record ``{"topic": "trace", "refused_more": {"rejected": N, "other_run": M}}``.
    """
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no trace.jsonl (not a run folder?)")
    records: list[dict[str, Any]] = []
    kept, more = 0, {"rejected": 0, "other_run": 0}
    with path.open("rb") as handle:
        for line in handle:
            if len(line) > MAX_LINE:
                continue
            try:
                record = json.loads(line)
            except (ValueError, RecursionError):
                continue
            if not (isinstance(record, dict) and isinstance(record.get("t"), (int, float))):
                continue
            if refused(record) or _of_another_run(record, None):
                kept += 1
                if kept > KEPT_REFUSED:
                    more["other_run" if _of_another_run(record, None) else "rejected"] += 1
                    continue
            records.append(record)
    if any(more.values()):
        records.append({"t": records[-1]["t"] if records else 0.0, "topic": "trace", "refused_more": more})
    return records


def session_of(records: list[dict[str, Any]]) -> str | None:
    """The run's own session: the one its trace opens with, else the one its monitoring's status
    messages carry (a refused one says nothing)."""
    for record in records:
        if record.get("topic") == "launcher" and record.get("started") and isinstance(record.get("session"), str):
            return record["session"]
        message = record.get("message")
        if isinstance(message, dict) and record.get("topic") == topics.STATUS and "rejected" not in record:
            return message.get("session")
    return None


def tell(records: list[dict[str, Any]], session: str | None = None) -> Story:
    """The story of one session (by default the run's own) from its records."""
    session = session or session_of(records)
    story = Story()
    spans: dict[str, Span] = {}
    last_reason = ""
    told = {id(record) for record in told_once(records, session or "")}
    for record in records:
        message: Any = record.get("message")  # any JSON: one not a message of its topic is told as rejected below
        t, topic = float(record["t"]), str(record.get("topic"))
        if topic == "trace":  # what a flood left beyond the records kept: counted
            more = record.get("refused_more") or {}
            story.rejected_more += int(more.get("rejected", 0))
            story.other_runs += int(more.get("other_run", 0))
            continue
        if topic in ("launcher", "observer"):
            if record.get("started") and story.start is None:  # the console's time zero
                story.start = t
            restart = record.get("restart")
            if isinstance(restart, dict):  # a node died and the launcher started it again
                story.restarts.append((t, _restart_text(restart)))
            continue
        if not is_real(record, session or ""):
            if _of_another_run(record, session):
                story.other_runs += 1
            else:
                story.rejected.append((t, topic, _why_rejected(record, session)))
            continue
        if id(record) not in told:
            continue  # a message sent again for a reader that may have missed it: told once
        story.start = t if story.start is None else story.start
        try:
            last_reason = _note(story, spans, topic, message["body"], t, last_reason)
        except (KeyError, TypeError, ValueError, AttributeError):
            story.rejected.append((t, topic, "not a message of its topic"))
    return story


def _restart_text(restart: dict[str, Any]) -> str:
    from pelea_py.core.trace import exit_cause

    code = restart.get("code")
    cause = exit_cause(code) if isinstance(code, int) else "died"
    return f"node {restart.get('node', '?')} {cause}: restarted ({restart.get('count', '?')})"


def _of_another_run(record: dict[str, Any], session: str | None) -> bool:
    """A whole message of a second run on the same ROS domain, sealed with its own secret (the trace
    says ``other_run``): this run's processes ignore it, but it claims nothing of this session, so it
    is counted apart, not told as a forgery. Anything less — a message naming another session that
    is not whole, or one naming this session whose seal fails — is rejected."""
    return isinstance(record.get("other_run"), str)


def _why_rejected(record: dict[str, Any], session: str | None) -> str:
    if "rejected" in record:
        return str(record["rejected"])
    if "oversized" in record:
        return f"{record['oversized']} bytes: over the size limit"
    message = record.get("message")
    if isinstance(message, dict):
        return f"session '{message.get('session')}' is not this run's '{session}'"
    return "not a pelea message"


def _note(story: Story, spans: dict[str, Span], topic: str, body: dict, t: float, last_reason: str) -> str:
    if topic == topics.ACTION_DISPATCH:
        key = str(body["dispatch_id"])
        if key not in spans:
            step = body["step"]
            spans[key] = Span(key, str(step["name"]), [str(a) for a in step.get("args", [])], t)
            story.spans.append(spans[key])
    elif topic == topics.ACTION_RESULT:
        span = spans.get(str(body["dispatch_id"]))
        if span is not None and span.end is None:
            span.end, span.status = t, str(body.get("status", ""))
    elif topic == topics.ROBOT_EVENTS:
        story.events.append((t, " ".join([str(body["name"]), *map(str, body.get("args", []))])))
    elif topic == topics.PLAN:
        steps = [" ".join([s["name"], *s.get("args", [])]) for s in body.get("steps", [])]
        story.plans.append((t, int(body["plan_id"]), steps, str(body.get("engine", ""))))
    elif topic == topics.STATUS:
        phase, reason = body.get("phase"), str(body.get("message", ""))
        if phase == "planning" and int(body.get("replans", 0)) > 0 and reason != last_reason:
            story.replans.append((t, reason))
            return reason
        if phase == "finished" and story.outcome is None:
            story.outcome = (t, str(body.get("outcome", "")), reason)
    return last_reason


def recoveries_told(story: Story, info: UseCaseInfo) -> list[tuple[float, str, str]]:
    """Each event's recovery in the therapist's words (see ``core/recovery_words``), with the planner's
    reason for the replan beside it: (time, sentence, reason). The recovery is the first plan made after
    the event; none, when the session ended first."""
    told = []
    for t, event in story.events:
        plan = next((steps for at, _, steps, _ in story.plans if at >= t), None)
        reason = next((why for at, why in story.replans if at >= t), "")
        if plan is None and story.outcome is None:
            continue  # still planning: nothing to tell yet
        steps = None if plan is None else [(words[0], words[1:]) for words in map(str.split, plan) if words]
        told.append((t, told_recovery(info, event, steps), reason))
    return told


_COLOURS = {"succeeded": "#4f8f4f", "running": "#f9a825", "failed": "#c62828", "timeout": "#c62828",
            "rejected": "#c62828"}


def timeline_svg(story: Story, width: int = 1100) -> str:
    """The Gantt-like strip: one row per action name, events and replans as marks above."""
    names = list(dict.fromkeys(s.action for s in story.spans))
    left, top, row = 190, 46, 20
    height = top + row * max(1, len(names)) + 40
    start = story.start or 0.0
    span = max(story.end - start, 1.0)
    scale = (width - left - 20) / span

    def x(t: float) -> float:
        return left + (t - start) * scale

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" class="timeline" width="{width}" height="{height}" '
           f'viewBox="0 0 {width} {height}" font-family="DejaVu Sans, sans-serif" font-size="11">',
           f'<rect width="{width}" height="{height}" fill="#ffffff"/>']
    for second in range(0, int(span) + 1, max(1, int(span // 10) or 1)):
        out.append(f'<line x1="{x(start + second):.1f}" y1="{top - 6}" x2="{x(start + second):.1f}" '
                   f'y2="{height - 30}" stroke="#e6e9ee"/><text x="{x(start + second):.1f}" y="{height - 16}" '
                   f'text-anchor="middle" fill="#6b7687">{second} s</text>')
    for index, name in enumerate(names):
        y = top + index * row
        weight = "#6b7687" if is_bookkeeping(name) else "#1d2430"
        out.append(f'<text x="{left - 8}" y="{y + 14}" text-anchor="end" fill="{weight}">{escape(name)}</text>')
    for span_ in story.spans:
        y = top + names.index(span_.action) * row
        end = span_.end if span_.end is not None else story.end
        colour = _COLOURS.get(span_.status, "#c62828")
        out.append(f'<rect class="span {escape(span_.status)}" data-step="{escape(span_.text)}" x="{x(span_.start):.1f}" '
                   f'y="{y + 3}" width="{max(2.0, (end - span_.start) * scale):.1f}" height="{row - 6}" rx="3" '
                   f'fill="{colour}"><title>{escape(span_.text)}: {escape(span_.status)}</title></rect>')
    for t, text in story.events:
        out.append(f'<g class="event"><line x1="{x(t):.1f}" y1="14" x2="{x(t):.1f}" y2="{height - 30}" '
                   f'stroke="#b35c00" stroke-width="2"/><text x="{x(t) + 4:.1f}" y="16" fill="#b35c00">⚡ '
                   f'{escape(text)}</text></g>')
    for t, text in story.restarts:
        out.append(f'<g class="restart"><line x1="{x(t):.1f}" y1="40" x2="{x(t):.1f}" y2="{height - 30}" '
                   f'stroke="#b3261e" stroke-dasharray="2 2"/><text x="{x(t) + 4:.1f}" y="44" fill="#b3261e">'
                   f'{escape(text.split(":")[0])}<title>{escape(text)}</title></text></g>')
    for t, reason in story.replans:
        out.append(f'<g class="replan"><line x1="{x(t):.1f}" y1="28" x2="{x(t):.1f}" y2="{height - 30}" '
                   f'stroke="#6a3fb5" stroke-dasharray="4 3"/><text x="{x(t) + 4:.1f}" y="32" fill="#6a3fb5">'
                   f'replan<title>{escape(reason)}</title></text></g>')
    if story.rejected_count:
        out.append(f'<text x="{left - 8}" y="{height - 30}" text-anchor="end" fill="#c62828">'
                   f'rejected ({story.rejected_count})</text>')
    if story.other_runs:
        out.append(f'<text class="other-runs" x="{left - 8}" y="{height - 16}" text-anchor="end" fill="#6b7687">'
                   f'other runs ignored ({story.other_runs})<title>messages of other sessions on this ROS domain, '
                   'which this one ignores</title></text>')
    for t, topic, why in story.rejected[:2000]:  # a flood: the first ones tell it
        out.append(f'<line class="rejected" x1="{x(t):.1f}" y1="{height - 40}" x2="{x(t):.1f}" y2="{height - 31}" '
                   f'stroke="#c62828"><title>rejected on {escape(topic)}: {escape(why)}</title></line>')
    if story.outcome:
        t, outcome, message = story.outcome
        out.append(f'<g class="outcome"><text x="{min(x(t), width - 10):.1f}" y="{height - 2}" text-anchor="end" '
                   f'font-weight="bold" fill="{"#2e7d32" if outcome == "goal-reached" else "#c62828"}">'
                   f'{escape(outcome)}<title>{escape(message)}</title></text></g>')
    out.append("</svg>")
    return "\n".join(out) + "\n"
