// A running session on the diagram: what the session's records say (the plan, what is done, the action in
// flight, the state reached), painted on the diagram and told in the Run panel; the live socket, the
// timeline strip, and replaying a finished run.

import {S} from './state.js';
import {child, events, findAction, findState, islandKey, islandOf, islands, kids} from './tree.js';
import {api, setStatus, snapshot} from './edits.js';
import {h} from './forms.js';

// The session as its records tell it: the plan, what is done, the action in flight, the state reached.
function sessionView(records) {
  const session = S.live.session ||
    (records.find(r => r.topic === '/pelea/status' && r.message && !r.rejected) || {message: {}}).message.session;
  const told = new Set();  // a copy sent again is news only when it is the only one heard
  const v = {plan: [], planId: null, done: new Set(), doneSteps: new Set(), running: null, runningIndex: null, state: null,
    event: null, replan: null, phase: '', message: '', outcome: null, failed: null};
  const workflow = child(S.tree, 'workflow');
  v.state = workflow ? workflow.attrs.start || null : null;
  const islandList = islands();
  for (const r of records) {
    const m = r.message;
    if (!m || r.rejected || m.session !== session || !m.body) continue;  // refused: never the session's
    const key = JSON.stringify([r.topic, m.body]);
    if (m.again && told.has(key)) continue;
    told.add(key);
    const b = m.body;
    if (r.topic === '/pelea/plan') { v.plan = b.steps || []; v.planId = b.plan_id; v.doneSteps = new Set(); }
    else if (r.topic === '/pelea/action_dispatch') { v.running = b.step.name; v.runningIndex = b.index; }
    else if (r.topic === '/pelea/action_result') {
      if (v.running === b.step.name) { v.running = null; }
      if (b.status === 'succeeded') {
        v.done.add(b.step.name);
        if (b.plan_id === v.planId) v.doneSteps.add(b.index);
        const action = findAction(b.step.name);
        const restorer = /^restore-island-(\d+)$/.exec(b.step.name);
        if (action && action.node.attrs.to) v.state = action.node.attrs.to;
        else if (restorer && islandList[+restorer[1] - 1]) v.state = islandList[+restorer[1] - 1].node.attrs['restoration-point'];
      } else v.failed = `${b.step.name} ${b.status.replaceAll('-', ' ')}${b.message ? ` (${b.message})` : ''}`;
    } else if (r.topic === '/robot/events') v.event = [b.name, ...(b.args || [])].join(' ');
    else if (r.topic === '/pelea/status') {
      v.phase = b.phase; v.message = b.message || '';
      if (b.phase === 'planning' && b.replans > 0) v.replan = b.message;
      if (b.phase === 'finished') v.outcome = b.outcome;
    }
  }
  return v;
}
export function paintLive() {
  const v = S.live.view;
  if (!v || !S.cy) return;
  S.cy.batch(() => {
    S.cy.elements().removeClass('live-done live-running live-state live-island live-event');
    if (!v.outcome && !S.live.replay) S.cy.elements().removeClass('plan-current');
    for (const name of v.done) {
      S.cy.getElementById(`action:${name}`).addClass('live-done');
      S.cy.$(`node.corrective[id $= "/${name}"]`).addClass('live-done');
    }
    if (v.running) {
      S.cy.getElementById(`action:${v.running}`).addClass('live-running');
      S.cy.$(`node.corrective[id $= "/${v.running}"]`).addClass('live-running');
    }
    if (v.state) {
      S.cy.getElementById(`state:${v.state}`).addClass('live-state');
      const found = findState(v.state);
      const island = found ? islandOf(found) : null;
      if (island) S.cy.getElementById(`island:${islandKey(island)}`).addClass('live-island');
    }
    if (v.event) S.cy.getElementById(`event:${v.event.split(' ')[0]}`).addClass('live-event');
  });
}
// The session's place (the action in flight, else the state reached) kept in view: out of view,
// the diagram is moved to it, at the zoom the therapist chose.
function followLive() {
  const here = S.cy.$('edge.live-running, node.corrective.live-running');
  const place = here.nonempty() ? here : S.cy.$('node.live-state');
  if (place.empty()) return;
  const box = place.boundingBox(), view = S.cy.extent();
  if (box.x1 >= view.x1 && box.x2 <= view.x2 && box.y1 >= view.y1 && box.y2 <= view.y2) return;
  S.cy.stop();
  S.cy.animate({center: {eles: place}, duration: 150});
}
function liveChanged() {
  const records = S.live.replay ? S.live.replay.records.slice(0, S.live.replay.at) : S.live.records;
  const ended = S.live.view && S.live.view.outcome;
  S.live.view = sessionView(records);
  if (S.live.view.outcome && !ended && !S.live.replay) {
    awaitExit(S.live.session);  // the finished run can be replayed now, and its exit status said
    setStatus(`session ${S.live.session} ended: ${S.live.view.outcome.replaceAll('-', ' ')}`,
              S.live.view.outcome !== 'goal-reached');  // not "started" still, nor the last event published
  }
  paintLive();
  followLive();
  const sensed = S.live.view.event ? S.live.view.event.split(' ')[0] : null;  // the tabs stay, only marked
  for (const tab of document.querySelectorAll('#canvas-tabs button')) {
    tab.classList.toggle('live-event', tab.dataset.tab === `event:${sensed}`);
  }
  renderRun();
  eventButtonsFollowReplay();
  scheduleTimeline();
}
// An event is for a running session: while a finished run is replayed its buttons are off, and say why.
function eventButtonsFollowReplay() {
  for (const button of document.querySelectorAll('#run-events button')) {
    button.disabled = Boolean(S.live.replay);
    button.title = S.live.replay ? 'a finished run is replayed: an event goes to a running session' : '';
  }
}
function scheduleTimeline() {
  clearTimeout(S.timelineTimer);
  S.timelineTimer = setTimeout(async () => {
    const replay = S.live.replay;
    const box = document.getElementById('timeline');
    const width = Math.max(600, Math.round(document.getElementById('canvas-area').clientWidth) - 20);
    const query = replay ? `run=${encodeURIComponent(replay.run)}&upto=${replay.at}&` : '';
    const response = await fetch(`/api/timeline?${query}width=${width}`).catch(() => null);
    if (!response || !response.ok) return;
    box.innerHTML = await response.text();
    box.hidden = false;
    S.cy.resize();
    await refreshTold(query);
  }, 300);
}
// Each event's recovery in the therapist's words (the server tells it from the run's own model, as
// pelea report does); the planner's reason one hover away.
async function refreshTold(query) {
  const answer = await fetch(`/api/told?${query}`).then(r => (r.ok ? r.json() : null)).catch(() => null);
  if (!answer) return;
  S.live.told = answer.told;
  document.getElementById('run-told').replaceChildren(...(answer.told.length ? answer.told.map(t =>
    h('li', {title: t.why ? `planner: ${t.why}` : ''}, `${t.at.toFixed(1)} s: ${t.text}`))
    : [h('li', {class: 'hint'}, 'no event yet')]));
  renderRun();
}
function connectLive() {
  if (S.live.socket) return;
  const socket = new WebSocket(`ws://${location.host}/ws`);
  S.live.socket = socket;
  socket.onmessage = e => {
    const data = JSON.parse(e.data);
    if (data.kind === 'attached') { S.live.session = data.session; S.live.records = data.records; S.live.replay = null; }
    else S.live.records.push(data.record);
    if (!S.live.replay) liveChanged();
  };
  socket.onclose = () => { S.live.socket = null; setTimeout(connectLive, 2000); };
}
function objectsOfType(type) {
  const problem = kids(child(S.tree, 'problems'), 'problem').find(p => p.attrs.name === document.getElementById('problem').value)
    || kids(child(S.tree, 'problems'), 'problem')[0];
  const parents = Object.fromEntries(kids(child(S.tree, 'types'), 'type').map(t => [t.attrs.name, t.attrs.parent]));
  const isA = (kind) => { for (let k = kind, n = 0; k && n < 50; k = parents[k], n += 1) if (k === type) return true; return !type; };
  return problem ? kids(child(problem, 'objects'), 'object').filter(o => isA(o.attrs.type)).map(o => o.attrs.name) : [];
}
export function renderRun() {
  const v = S.live.view;
  const status = document.getElementById('run-status');
  if (S.live.replay) {
    const {run, step, steps} = S.live.replay, here = steps[step - 1];
    status.textContent = `replaying ${run}: step ${step} of ${steps.length}${here ? ` — ${here.said}` : ' — the start'}`;
    status.className = 'live';
  } else if (S.live.session) {
    const outcome = v && v.outcome ? ` — ${v.outcome}` : '';
    status.textContent = `session ${S.live.session}: ${v ? v.phase || 'starting' : 'starting'}${outcome}` +
      (v && v.replan && !(S.live.told && S.live.told.length) ? '\nreplanning after an event' : '') +
      (v && v.failed ? `\nlast failure: ${v.failed}` : '') +
      (S.live.ended && S.live.ended.session === S.live.session
        ? `\npelea run exited ${S.live.ended.code}: ${S.live.ended.meaning}` : '');
    status.className = v && v.outcome ? (v.outcome === 'goal-reached' ? 'goal' : 'failed') : 'live';
  }
  const planBox = document.getElementById('run-plan');
  if (!v || !v.plan.length) { planBox.replaceChildren(h('p', {class: 'hint'}, 'no plan yet')); return; }
  planBox.replaceChildren(...v.plan.map((step, i) => h('div', {class: `plan-step${v.doneSteps.has(i) ? ' done' : ''}${v.running === step.name && v.runningIndex === i ? ' running' : ''}`,
    title: `(${[step.name, ...(step.args || [])].join(' ')})`}, `${i + 1}. ${stepInWords(step)}`)));
}
// A plan step as the Run panel says it: the model's actions as they are, the architecture's own
// bookkeeping in the words the server gives (those of the recovery told), its PDDL name on hover.
function stepInWords(step) {
  const words = (S.analysis.step_words || {})[step.name];
  return words || `(${[step.name, ...(step.args || [])].join(' ')})`;
}
// The event buttons change with the model, not with each message: a button pressed while the
// session talks stays the same button, with the objects chosen for it.
export function renderEventButtons() {
  const eventsBox = document.getElementById('run-events');
  eventsBox.replaceChildren(...events().map(e => {
    const selects = kids(e, 'param').map(p => h('select', {'data-param': p.attrs.name},
      ...objectsOfType(p.attrs.type).map(o => h('option', {value: o}, o))));
    return h('div', {class: 'event-row row'}, h('button', {'data-inject': e.attrs.name, onclick: () => inject(e.attrs.name, selects)},
      `⚡ ${e.attrs.name}`), ...selects);
  }));
  eventButtonsFollowReplay();
}
async function inject(name, selects) {
  const answer = await api('/api/run/inject', {event: name, args: selects.map(s => s.value)});
  if (answer) setStatus(answer.message);
}
export async function runStart() {
  if (snapshot() !== S.saved) { setStatus('save the use case first: the session runs the saved model', true); return; }
  setStatus('starting the session…');
  const settings = document.getElementById('run-settings').value.split('\n').map(x => x.trim()).filter(Boolean);
  const answer = await api('/api/run/start', {problem: document.getElementById('problem').value,
    target: document.getElementById('run-target').value, settings});
  if (answer) { setStatus(`session ${answer.session} started`); connectLive(); }
}
export async function runAttach() {
  const answer = await api('/api/run/attach', {namespace: document.getElementById('run-namespace').value});
  if (answer) { setStatus(`attached to ${answer.session}`); connectLive(); }
}
export async function runStop() {
  const answer = await api('/api/run/stop', {});
  if (answer) setStatus(answer.message);
}
// After the outcome, pelea run stops its nodes and exits: the Run panel says its exit status (a
// session started here; one only attached to is another process's) once it has.
async function awaitExit(session) {
  for (let tries = 0; tries < 60; tries += 1) {
    const answer = await refreshRuns();
    if (!answer || S.live.session !== session || (answer.ended && answer.ended.session === session)) return;
    if (!answer.ended && !answer.running && tries > 2) return;  // not started here: no exit status to wait for
    await new Promise(resolve => setTimeout(resolve, 1000));
  }
}
export async function refreshRuns() {
  const answer = await api('/api/runs');
  if (!answer) return null;
  S.live.ended = answer.ended;
  renderRun();
  const select = document.getElementById('replay-run');
  select.replaceChildren(...answer.runs.map(r => h('option', {value: r}, r)));
  // The running sessions one may attach to: the one without a namespace, and each namespaced one (a room).
  const rooms = document.getElementById('run-namespace');
  const chosen = rooms.value;
  rooms.replaceChildren(h('option', {value: ''}, 'the session without a namespace'),
    ...(answer.namespaces || []).map(ns => h('option', {value: ns}, `the session in ${ns}`)));
  rooms.value = [...rooms.options].some(o => o.value === chosen) ? chosen : '';
  if (answer.attached) connectLive();
  return answer;
}
export async function replayLoad() {
  const run = document.getElementById('replay-run').value;
  if (!run) return;
  const answer = await api(`/api/trace?run=${encodeURIComponent(run)}`);
  if (!answer) return;
  const slider = document.getElementById('replay-slider');
  const steps = stepsOf(answer.records);
  S.live.replay = {run, records: answer.records, steps, step: steps.length, at: answer.records.length};
  S.live.session = null;
  slider.max = String(steps.length); slider.value = slider.max; slider.disabled = false;
  replayMove();
}
// A replay moves by the session's steps, as a therapist counts them: each action done (or failed), each
// event sensed, the end; not by the trace's records (hundreds of messages between the nodes).
function stepsOf(records) {
  const session = (records.find(r => r.topic === '/pelea/status' && r.message && !r.rejected) || {message: {}}).message.session;
  const steps = [];
  records.forEach((r, index) => {
    const b = r.message && !r.rejected && r.message.session === session && !r.message.again ? r.message.body : null;
    if (!b) return;
    let said = null;
    if (r.topic === '/pelea/action_result') said = `${[b.step.name, ...(b.step.args || [])].join(' ')} ${b.status.replaceAll('-', ' ')}`;
    else if (r.topic === '/robot/events') said = `⚡ ${[b.name, ...(b.args || [])].join(' ')}`;
    else if (r.topic === '/pelea/status' && b.phase === 'finished') said = `the end: ${(b.outcome || '').replaceAll('-', ' ')}`;
    if (said && !(steps.length && steps[steps.length - 1].said === said && steps[steps.length - 1].at === index)) {
      steps.push({at: index + 1, said, t: r.t});
    }
  });
  return steps;
}
export function replayMove() {
  const replay = S.live.replay;
  if (!replay) return;
  replay.step = +document.getElementById('replay-slider').value;
  const here = replay.steps[replay.step - 1];
  // the last step shown takes the records up to the next step's (the plan made after an event comes with it)
  const next = replay.steps[replay.step];
  replay.at = replay.step === 0 ? 0 : next ? next.at - 1 : replay.records.length;
  const start = replay.records.length ? replay.records[0].t : 0;
  document.getElementById('replay-at').textContent = here ? `${(here.t - start).toFixed(2)} s` : '';
  liveChanged();
}
