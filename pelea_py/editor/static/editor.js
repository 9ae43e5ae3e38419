// The use-case editor: the model is the XML tree the server sends ({tag, attrs, text, children});
// every edit changes that tree, is kept for undo, and is checked by the server (pelea check's checks).
'use strict';

const ROOT_ORDER = ['description', 'types', 'predicates', 'functions', 'workflow', 'events', 'problems'];
const EVENT_ORDER = ['param', 'unexpected', 'corrective-action'];
const PROBLEM_ORDER = ['objects', 'init', 'goal'];
const EFFECTS = ['add', 'delete', 'increase', 'decrease', 'assign'];
const S = {
  tree: null, catalogues: {}, analysis: {messages: [], parameters: {}, pddl: {}, problems: []},
  file: null, selected: null, tab: 'flow', undo: [], redo: [], saved: '', connectFrom: null,
  plan: null, planStep: null,
  live: {records: [], session: null, view: null, replay: null, socket: null},
};
let cy = null;

// ---- the tree ---------------------------------------------------------------------------------
const el = (tag, attrs = {}, children = []) => ({tag, attrs, text: null, children});
const kids = (node, tag) => (node ? node.children.filter(c => c.tag === tag) : []);
const child = (node, tag) => kids(node, tag)[0] || null;
function ensure(parent, tag, order) {
  let found = child(parent, tag);
  if (found) return found;
  found = el(tag);
  const rank = order.indexOf(tag);
  const at = parent.children.findIndex(c => order.indexOf(c.tag) > rank);
  if (at < 0) parent.children.push(found); else parent.children.splice(at, 0, found);
  return found;
}
const section = tag => ensure(S.tree, tag, ROOT_ORDER);
// What the page draws must not change the model: a missing section is shown as a ghost,
// which joins the tree only when something is added to it (attach, inside an edit).
const ghosts = new WeakMap();
function ghost(parent, tag, order) {
  const found = child(parent, tag);
  if (found) return found;
  const node = el(tag);
  ghosts.set(node, {parent, order});
  return node;
}
function attach(node) {
  const place = ghosts.get(node);
  if (!place) return;
  ghosts.delete(node);
  attach(place.parent);
  if (child(place.parent, node.tag)) return;
  const rank = place.order.indexOf(node.tag);
  const at = place.parent.children.findIndex(c => place.order.indexOf(c.tag) > rank);
  if (at < 0) place.parent.children.push(node); else place.parent.children.splice(at, 0, node);
}
const remove = (parent, node) => { parent.children.splice(parent.children.indexOf(node), 1); };
const args = text => (text || '').trim().split(/\s+/).filter(Boolean);

// Every element of the workflow, with the group (island or enabling) it is in.
function flow(node = child(S.tree, 'workflow'), group = null, out = []) {
  for (const c of (node ? node.children : [])) {
    out.push({node: c, parent: node, group});
    if (c.tag === 'island' || c.tag === 'enabling') flow(c, c, out);
  }
  return out;
}
const states = () => flow().filter(f => f.node.tag === 'state');
const actions = () => flow().filter(f => f.node.tag === 'action');
const islands = () => flow().filter(f => f.node.tag === 'island');
const loops = () => flow().filter(f => f.node.tag === 'for-loop' || f.node.tag === 'while-loop');
const events = () => kids(child(S.tree, 'events'), 'event');
// The island a workflow element is in, through any enabling group between them.
function islandOf(found) {
  for (let group = found.group; group; group = (flow().find(f => f.node === group) || {}).group) {
    if (group.tag === 'island') return group;
  }
  return null;
}
const islandKey = (island) => island.attrs.name || `#${islands().findIndex(f => f.node === island) + 1}`;
const findState = id => states().find(f => f.node.attrs.id === id);
const findAction = name => actions().find(f => f.node.attrs.name === name);
const predicateNames = () => kids(child(S.tree, 'predicates'), 'predicate').map(p => p.attrs.name);
const functionNames = () => kids(child(S.tree, 'functions'), 'function').map(p => p.attrs.name);
const typeNames = () => kids(child(S.tree, 'types'), 'type').map(t => t.attrs.name);
function uniqueName(base, taken) {
  let n = 1;
  while (taken.includes(`${base}-${n}`)) n += 1;
  return `${base}-${n}`;
}

// ---- edits, undo and checks ---------------------------------------------------------------------
const snapshot = () => JSON.stringify({tree: S.tree, catalogues: S.catalogues});
function restore(text) {
  const {tree, catalogues} = JSON.parse(text);
  S.tree = tree; S.catalogues = catalogues;
}
// Run an edit on the tree: kept for undo, redrawn, checked.
function edit(change) {
  const before = snapshot();
  change();
  if (snapshot() === before) return;
  S.undo.push(before); S.redo = [];
  changed();
}
function changed() {
  render();
  scheduleCheck();
}
function undo() { if (S.undo.length) { S.redo.push(snapshot()); restore(S.undo.pop()); changed(); } }
function redo() { if (S.redo.length) { S.undo.push(snapshot()); restore(S.redo.pop()); changed(); } }

let checkTimer = null, checkSeq = 0;
function scheduleCheck() {
  clearTimeout(checkTimer);
  checkSeq += 1;  // a check still in flight describes an older tree: its answer is dropped
  setStatus('checking…');
  checkTimer = setTimeout(runCheck, 300);
}
async function runCheck() {
  const seq = ++checkSeq;
  const answer = await api('/api/check', {tree: S.tree, catalogues: S.catalogues});
  if (seq !== checkSeq || !answer) return;
  // a model that does not compile still shows the parameters it had when it last did
  if (!Object.keys(answer.parameters).length) answer.parameters = S.analysis.parameters;
  S.analysis = answer;
  render();
  summarize();
}
function summarize() {
  const errors = S.analysis.messages.filter(m => m.severity === 'error').length;
  const warnings = S.analysis.messages.length - errors;
  const dirty = snapshot() !== S.saved ? ' · unsaved changes' : '';
  const done = S.done ? `${S.done} · ` : '';  // what the last edit did besides, said once
  S.done = '';
  setStatus(errors ? `${done}${errors} error(s), ${warnings} warning(s)${dirty}`
                   : `${done}no errors, ${warnings} warning(s)${dirty}`, errors > 0);
}
// A check's message as the page says it: shown on its element, so without the model file's
// "model.xml:12: " (a new use case has no file yet; a catalogue's file name stays).
const said = m => m.text.replace(/^[^:\s]+\.xml:\d+: /, '');
function setStatus(text, error = false) {
  const status = document.getElementById('status');
  status.textContent = text;
  status.title = text;
  status.className = error ? 'error' : '';
}
async function api(path, body) {
  let response;
  try {
    response = await fetch(path, {method: body === undefined ? 'GET' : 'POST',
      headers: {'Content-Type': 'application/json'}, body: body === undefined ? undefined : JSON.stringify(body)});
  } catch (error) {
    setStatus(`the editor's server does not answer (${error.message}); is pelea edit still running?`, true);
    return null;
  }
  const answer = await response.json().catch(() => ({error: `answer ${response.status}`}));
  if (response.status === 409 && answer.conflict) return answer;
  if (!response.ok) { setStatus(answer.error || `error ${response.status}`, true); return null; }
  return answer;
}

// ---- where each message belongs ------------------------------------------------------------------
// The key of the element a tree node belongs to: what is selected, flagged and shown.
function keyOf(node, ancestors) {
  const chain = [...ancestors, node];
  for (let i = chain.length - 1; i >= 0; i -= 1) {
    const n = chain[i], parent = chain[i - 1];
    switch (n.tag) {
      case 'state': return `state:${n.attrs.id}`;
      case 'action': return `action:${n.attrs.name}`;
      case 'island': return `island:${islandKey(n)}`;
      case 'for-loop': case 'while-loop': return `loop:${n.attrs.state}`;
      case 'corrective-action': return `corrective:${parent.attrs.name}/${n.attrs.name}`;
      case 'event': return `event:${n.attrs.name}`;
      case 'predicate': return `predicate:${n.attrs.name}`;
      case 'function': return `function:${n.attrs.name}`;
      case 'type': return `type:${n.attrs.name}`;
      case 'problem': return `problem:${n.attrs.name}`;
      case 'workflow': return 'workflow';
      default:
    }
  }
  return 'model';
}
function keyOfPath(path) {
  let node = S.tree; const ancestors = [];
  for (const index of path || []) {
    const next = node.children[index];
    if (!next) break;
    ancestors.push(node); node = next;
  }
  return keyOf(node, ancestors);
}
function flags() {
  const found = {};
  for (const m of S.analysis.messages) {
    const key = m.catalogue ? `catalogue:${m.catalogue}` : keyOfPath(m.path);
    if (found[key] !== 'error') found[key] = m.severity;
  }
  return found;
}
const flagClass = (f, key) => (f[key] ? ` has-${f[key]}` : '');

// ---- drawing ---------------------------------------------------------------------------------------
function paramText(name) {
  const params = S.analysis.parameters[name];
  return params ? `(${params.map(p => `?${p[0]}`).join(' ')})` : '';
}
// A row not filled in yet is drawn as such, not as "undefined".
const named = (name, kind) => name || `(${kind}?)`;
function factLine(f) {
  const text = `${named(f.attrs.predicate, 'predicate')} ${f.attrs.args || ''}`.trim();
  return f.attrs.negated === 'true' ? `¬ ${text}` : text;
}
function effectLine(e) {
  if (e.tag === 'add') return `+ ${named(e.attrs.predicate, 'predicate')} ${e.attrs.args || ''}`.trim();
  if (e.tag === 'delete') return `− ${named(e.attrs.predicate, 'predicate')} ${e.attrs.args || ''}`.trim();
  return `${e.tag} ${named(e.attrs.function, 'function')} ${e.attrs.args || ''} ${e.attrs.value ?? ''}`.replace(/\s+/g, ' ').trim();
}
function box(id, lines, extra = {}) {
  const width = Math.max(...lines.map(l => l.length)) * 6.6 + 22;
  return {group: 'nodes', data: {id, label: lines.join('\n'), w: Math.max(70, width), h: lines.length * 15 + 14, ...extra}};
}
function loopNote(stateId) {
  return loops().filter(l => l.node.attrs.state === stateId).map(({node}) => (node.tag === 'for-loop'
    ? `↻ for ${node.attrs.counter} < ${node.attrs.bound} ${node.attrs['bound-args'] || ''}`.trim()
    : `↻ while not ${node.attrs.until} ${node.attrs['until-args'] || ''}`.trim()));
}
function flowElements() {
  const out = [], f = flags();
  const start = (child(S.tree, 'workflow') || {attrs: {}}).attrs.start;
  const points = new Set(islands().map(i => i.node.attrs['restoration-point']));
  flow().forEach(({node, group}, index) => {
    if (node.tag === 'island') {
      out.push({group: 'nodes', data: {id: `island:${islandKey(node)}`, label: `island ${islandKey(node)}`},
        classes: `island${flagClass(f, `island:${islandKey(node)}`)}`});
    } else if (node.tag === 'enabling') {
      out.push({group: 'nodes', data: {id: `enabling:${index}`, label: `enabled by ${node.attrs.predicate} ${node.attrs.args || ''}`,
        parent: group ? groupId(group) : undefined}, classes: 'enabling'});
    }
  });
  for (const {node, group} of states()) {
    const id = node.attrs.id;
    const lines = [(points.has(id) ? '↺ ' : '') + id];
    if (node.attrs.label) lines.push(`“${node.attrs.label}”`);
    lines.push(...kids(node, 'fact').map(factLine), ...loopNote(id));
    const classes = ['state', points.has(id) ? 'rp' : '', id === start ? 'start' : '', flagClass(f, `state:${id}`).trim()];
    const box_ = box(`state:${id}`, lines, {parent: group ? groupId(group) : undefined});
    box_.classes = classes.filter(Boolean).join(' ');
    if (node.attrs.x !== undefined && node.attrs.y !== undefined) box_.position = {x: +node.attrs.x, y: +node.attrs.y};
    out.push(box_);
  }
  const known = new Set(states().map(s => s.node.attrs.id));
  const loopLast = new Set(loops().filter(l => l.node.tag === 'for-loop').map(l => l.node.attrs.last));
  const loopExit = new Set(loops().map(l => l.node.attrs.exit));
  const byId = Object.fromEntries(out.filter(e => e.group === 'nodes').map(e => [e.data.id, e]));
  for (const {node} of actions()) {
    const name = node.attrs.name;
    let target = node.attrs.to;
    if (!target || !known.has(target)) {  // an open end: a dot to the right of the state it leaves
      target = `end:${name}`;
      const end = {group: 'nodes', data: {id: target, label: node.attrs.to ? `? ${node.attrs.to}` : '', w: 14, h: 14}, classes: 'end'};
      const from = byId[`state:${node.attrs.from}`];
      if (from && from.position) end.position = {x: from.position.x + from.data.w / 2 + 150, y: from.position.y};
      out.push(end);
    } else target = `state:${target}`;
    let source = `state:${node.attrs.from}`;
    if (!known.has(node.attrs.from)) {
      source = `start:${name}`;
      out.push({group: 'nodes', data: {id: source, label: `? ${node.attrs.from || ''}`, w: 14, h: 14}, classes: 'end'});
    }
    const classes = ['action', loopLast.has(name) ? 'loop-back' : '', loopExit.has(name) ? 'loop-exit' : '',
      flagClass(f, `action:${name}`).trim(), planClass(name)];
    out.push({group: 'edges', data: {id: `action:${name}`, source, target, label: `${name}${paramText(name)}`},
      classes: classes.filter(Boolean).join(' ')});
  }
  return out;
}
function groupId(group) {
  if (group.tag === 'island') return `island:${islandKey(group)}`;
  return `enabling:${flow().findIndex(f => f.node === group)}`;
}
function eventElements(event) {
  const f = flags(), name = event.attrs.name;
  const params = kids(event, 'param').map(p => `?${p.attrs.name} - ${p.attrs.type || 'object'}`).join(' ');
  const changes = child(event, 'unexpected') ? child(event, 'unexpected').children.map(effectLine) : [];
  const out = [box(`event:${name}`, [`⚡ ${name} ${params ? `(${params})` : ''}`.trim(), ...changes])];
  out[0].classes = `event${flagClass(f, `event:${name}`)}`;
  out[0].position = {x: 120, y: 120};
  let previous = `event:${name}`;
  kids(event, 'corrective-action').forEach((ca, i) => {
    const id = `corrective:${name}/${ca.attrs.name}`;
    const lines = [`${ca.attrs.name}${paramText(ca.attrs.name)}`, ...kids(ca, 'fact').map(factLine),
      ...ca.children.filter(c => EFFECTS.includes(c.tag)).map(effectLine)];
    const node = box(id, lines);
    node.classes = `corrective${flagClass(f, id)} ${planClass(ca.attrs.name)}`;
    node.position = ca.attrs.x !== undefined ? {x: +ca.attrs.x, y: +ca.attrs.y} : {x: 120 + 260 * (i + 1), y: 220};
    out.push(node);
    out.push({group: 'edges', data: {id: `then:${id}`, source: previous, target: id, label: i ? 'then' : 'corrected by'},
      classes: 'then'});
    previous = id;
  });
  return out;
}
function planClass(name) {
  // a session shown on the diagram has its own action in flight: the Plan tab's step is not drawn too
  if (!S.plan || S.planStep === null || (S.live.view && !S.live.view.outcome && !S.live.replay)) return '';
  return S.plan.steps[S.planStep] && S.plan.steps[S.planStep].action === name ? 'plan-current' : '';
}
const STYLE = [
  // Sized by their text: boxes only; an island or an enabling group is as big as what it holds.
  {selector: 'node[w]', style: {width: 'data(w)', height: 'data(h)'}},
  {selector: 'node', style: {shape: 'round-rectangle', label: 'data(label)',
    'text-wrap': 'wrap', 'text-valign': 'center', 'text-halign': 'center', 'font-size': 11, 'background-color': '#fff',
    'border-width': 1.5, 'border-color': '#5b6b80', 'font-family': 'ui-monospace, monospace'}},
  {selector: 'node.state.rp', style: {'border-width': 3, 'border-style': 'double', 'border-color': '#1d6b3a'}},
  {selector: 'node.state.start', style: {'background-color': '#eef6ff'}},
  {selector: 'node.island', style: {shape: 'round-rectangle', 'background-color': '#dceefe', 'background-opacity': 0.55,
    'border-color': '#6d9bd1', 'border-style': 'dashed', 'text-valign': 'top', 'text-halign': 'center', 'font-weight': 'bold',
    'font-family': 'system-ui, sans-serif', padding: 18, 'font-size': 12, color: '#1f4f8a'}},
  {selector: 'node.enabling', style: {'background-color': '#f4efe1', 'border-style': 'dotted', 'text-valign': 'top', padding: 12}},
  {selector: 'node.end', style: {shape: 'ellipse', 'background-color': '#5b6b80', 'font-size': 9, 'text-valign': 'bottom'}},
  {selector: 'node.event', style: {'background-color': '#fff1e6', 'border-color': '#b35c00'}},
  {selector: 'node.corrective', style: {'background-color': '#fff8ec', 'border-color': '#b35c00'}},
  {selector: 'edge', style: {'curve-style': 'bezier', 'target-arrow-shape': 'triangle', width: 1.6, 'line-color': '#5b6b80',
    'target-arrow-color': '#5b6b80', label: 'data(label)', 'font-size': 10, 'text-background-color': '#fff',
    'text-background-opacity': 0.9, 'text-background-padding': 2, 'font-family': 'ui-monospace, monospace'}},
  {selector: 'edge.loop-back', style: {'line-style': 'dashed', 'line-color': '#6a3fb5', 'target-arrow-color': '#6a3fb5'}},
  {selector: 'edge.loop-exit', style: {'line-color': '#1d6b3a', 'target-arrow-color': '#1d6b3a'}},
  {selector: 'edge.then', style: {'line-style': 'dotted', 'line-color': '#b35c00', 'target-arrow-color': '#b35c00'}},
  {selector: 'node.has-warning', style: {'border-color': '#c77700', 'border-width': 3}},
  {selector: 'edge.has-warning', style: {'line-color': '#c77700', 'target-arrow-color': '#c77700', width: 3}},
  {selector: 'node.has-error', style: {'border-color': '#d32f2f', 'border-width': 3, 'background-color': '#fdecea'}},
  {selector: 'edge.has-error', style: {'line-color': '#d32f2f', 'target-arrow-color': '#d32f2f', width: 3}},
  {selector: 'node.plan-current', style: {'background-color': '#ffe082', 'border-width': 3, 'border-color': '#f9a825'}},
  {selector: 'edge.plan-current', style: {'line-color': '#f9a825', 'target-arrow-color': '#f9a825', width: 5}},
  {selector: 'edge.live-done', style: {'line-color': '#4f8f4f', 'target-arrow-color': '#4f8f4f', width: 3}},
  {selector: 'node.live-done', style: {'border-color': '#4f8f4f', 'border-width': 3}},
  {selector: 'edge.live-running', style: {'line-color': '#f9a825', 'target-arrow-color': '#f9a825', width: 6}},
  {selector: 'node.live-running', style: {'background-color': '#ffe082', 'border-color': '#f9a825', 'border-width': 4}},
  {selector: 'node.live-state', style: {'background-color': '#c8e6c9', 'border-color': '#2e7d32', 'border-width': 4}},
  {selector: 'node.island.live-island', style: {'background-color': '#b9dcff', 'border-style': 'solid', 'border-width': 3}},
  {selector: 'node.event.live-event', style: {'background-color': '#ffb74d'}},
  {selector: ':selected', style: {'overlay-color': '#2f6fbd', 'overlay-opacity': 0.18, 'overlay-padding': 4}},
];

function drawCanvas(fit = false) {
  const event = S.tab.startsWith('event:') ? events().find(e => `event:${e.attrs.name}` === S.tab) : null;
  const elements = event ? eventElements(event) : flowElements();
  const positioned = elements.filter(e => e.group === 'nodes' && e.position).length;
  const layoutAll = elements.some(e => e.group === 'nodes' && e.classes && /state|corrective/.test(e.classes) && !e.position);
  spread(elements);
  const pan = cy.pan(), zoom = cy.zoom();
  cy.batch(() => { cy.elements().remove(); cy.add(elements); });
  if (layoutAll || positioned === 0) runLayout(); else if (fit) readableView(); else { cy.zoom(zoom); cy.pan(pan); }
  if (S.selected) cy.getElementById(S.selected).select();
  paintLive();
}
// A layout written by hand for small boxes is spread out (same arrangement, larger scale) until no
// two boxes overlap; moving a box then keeps every box's position as drawn.
function spread(elements) {
  const boxes = elements.filter(e => e.group === 'nodes' && e.position);
  const labels = {};  // two boxes an arrow joins: room for its label between them
  for (const e of elements.filter(x => x.group === 'edges')) {
    const pair = [e.data.source, e.data.target].sort().join('|');
    labels[pair] = Math.max(labels[pair] || 0, e.data.label.length * 6 + 24);
  }
  let scale = 1;
  for (let i = 0; i < boxes.length; i += 1) {
    for (let j = i + 1; j < boxes.length; j += 1) {
      const a = boxes[i], b = boxes[j];
      const dx = Math.abs(a.position.x - b.position.x), dy = Math.abs(a.position.y - b.position.y);
      const gap = Math.max(110, labels[[a.data.id, b.data.id].sort().join('|')] || 0);
      const needX = (a.data.w + b.data.w) / 2 + gap, needY = (a.data.h + b.data.h) / 2 + 30;
      if (dx >= needX || dy >= needY) continue;
      scale = Math.max(scale, Math.min(dx ? needX / dx : Infinity, dy ? needY / dy : Infinity));
    }
  }
  if (scale > 1 && Number.isFinite(scale)) {
    for (const b of boxes) b.position = {x: b.position.x * Math.min(scale, 8), y: b.position.y * Math.min(scale, 8)};
  }
}
function fitView() {
  cy.fit(undefined, 30);
  if (cy.zoom() > 1.2) { cy.zoom(1.2); cy.center(); }
}
// Below this zoom a box's text is a few pixels high: drawn, but not read.
const READABLE_ZOOM = 0.7;
// How a diagram opens (and after Layout): all of it when its text still reads at that size; else
// its beginning — the start state's side — at a size that reads, the rest a drag away (Fit shows
// all of it, on request). A long nominal flow fitted whole was drawn at a third of its size.
function readableView() {
  fitView();
  if (cy.zoom() >= READABLE_ZOOM || cy.elements().empty()) return;
  const box = cy.elements().boundingBox();
  const start = cy.nodes('.start');
  const middle = start.nonempty() ? start.position('y') : (box.y1 + box.y2) / 2;
  cy.zoom(READABLE_ZOOM);
  cy.pan({x: 30 - box.x1 * READABLE_ZOOM, y: cy.height() / 2 - middle * READABLE_ZOOM});
}
// Says so when part of the diagram is out of view, so nothing drawn is missed.
function showViewHint() {
  const view = cy.extent(), box = cy.elements().boundingBox();
  const hidden = cy.elements().nonempty() && (box.x1 < view.x1 - 1 || box.x2 > view.x2 + 1 || box.y1 < view.y1 - 1 ||
                                              box.y2 > view.y2 + 1);
  document.getElementById('view-hint').hidden = !hidden;
}
function runLayout() {
  cy.layout({name: 'dagre', rankDir: 'LR', nodeSep: 30, rankSep: 110, fit: false}).run();
  readableView();
}
// Keep the diagram's layout in the model (x/y of states and corrective actions).
function keepLayout() {
  edit(() => {
    cy.nodes('.state, .corrective').forEach(n => {
      const node = nodeFor(n.id());
      if (node) { node.attrs.x = String(Math.round(n.position('x'))); node.attrs.y = String(Math.round(n.position('y'))); }
    });
  });
}
function nodeFor(key) {
  const [kind, rest] = [key.slice(0, key.indexOf(':')), key.slice(key.indexOf(':') + 1)];
  if (kind === 'state') return (findState(rest) || {}).node;
  if (kind === 'action') return (findAction(rest) || {}).node;
  if (kind === 'island') return (islands().find(i => islandKey(i.node) === rest) || {}).node;
  if (kind === 'event') return events().find(e => e.attrs.name === rest);
  if (kind === 'corrective') {
    const [eventName, name] = rest.split('/');
    return kids(events().find(e => e.attrs.name === eventName), 'corrective-action').find(c => c.attrs.name === name);
  }
  if (kind === 'loop') return (loops().find(l => l.node.attrs.state === rest) || {}).node;
  const table = {predicate: ['predicates', 'predicate'], function: ['functions', 'function'], type: ['types', 'type'],
    problem: ['problems', 'problem']}[kind];
  return table ? kids(child(S.tree, table[0]), table[1]).find(n => n.attrs.name === rest) : null;
}

// A state dropped inside an island's box joins it; dropped outside every island, it leaves its own.
function dropped(node) {
  const id = node.id().slice('state:'.length);
  const found = findState(id);
  if (!found) return;
  const others = cy.nodes('.state').not(node);
  const at = node.position();  // where the hand put it: which island it was put in
  const home = islandOf(found);
  const target = islands().find(({node: island}) => {
    const box_ = cy.getElementById(`island:${islandKey(island)}`);
    if (!box_.length || home === island) return false;
    const bb = box_.boundingBox();
    return at.x > bb.x1 && at.x < bb.x2 && at.y > bb.y1 && at.y < bb.y2;
  });
  const p = clearOf(node, at, others);
  node.position(p);
  const current = home ? cy.getElementById(`island:${islandKey(home)}`) : null;
  edit(() => {
    found.node.attrs.x = String(Math.round(p.x)); found.node.attrs.y = String(Math.round(p.y));
    others.forEach(n => {  // the diagram as drawn (spread out, perhaps) becomes the layout
      const other = nodeFor(n.id());
      if (other) { other.attrs.x = String(Math.round(n.position('x'))); other.attrs.y = String(Math.round(n.position('y'))); }
    });
    if (target) moveInto(found, target.node);
    else if (current && current.length && current.children().length > 1) {
      const bb = current.children().not(node).boundingBox();
      const inside = at.x > bb.x1 - 40 && at.x < bb.x2 + 40 && at.y > bb.y1 - 40 && at.y < bb.y2 + 40;  // where put
      if (!inside) moveInto(found, child(S.tree, 'workflow'));
    }
  });
}
// Where a box dropped on (or close beside) another goes: just below it, clear of every box. Left
// overlapping, the next drawing spreads the whole diagram apart (see spread): every box flung far
// from where it was drawn, for one box put down in the wrong place.
function clearOf(node, p, others) {
  let {x, y} = p;
  for (let tries = 0; tries < 100; tries += 1) {
    const hit = others.filter(n => Math.abs(n.position('x') - x) < (n.data('w') + node.data('w')) / 2 + 110 &&
                                   Math.abs(n.position('y') - y) < (n.data('h') + node.data('h')) / 2 + 30);
    if (hit.empty()) break;
    const lowest = hit.max(n => n.position('y') + n.data('h') / 2).ele;
    y = lowest.position('y') + (lowest.data('h') + node.data('h')) / 2 + 31;
  }
  return {x, y};
}
// A state joins (or leaves) a group with the actions that leave it: an action belongs with its source.
function moveInto(found, group) {
  const leaving = actions().filter(a => a.node.attrs.from === found.node.attrs.id && a.parent === found.parent);
  for (const each of [found, ...leaving]) {
    remove(each.parent, each.node);
    group.children.push(each.node);
  }
}

// ---- the side panels ---------------------------------------------------------------------------
function h(tag, props = {}, ...content) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k.startsWith('on')) node.addEventListener(k.slice(2), v);
    else if (k === 'class') node.className = v;
    else if (v !== undefined && v !== null && v !== false) node.setAttribute(k, v === true ? '' : v);
  }
  for (const c of content.flat()) if (c !== null && c !== undefined) node.append(c.nodeType ? c : String(c));
  return node;
}
// A text input bound to one attribute (empty: the attribute is left out).
function attrInput(node, attr, props = {}) {
  return h('input', {type: 'text', value: node.attrs[attr] || '', 'data-attr': attr, ...props,
    onchange: e => edit(() => { const v = e.target.value.trim(); if (v) node.attrs[attr] = v; else delete node.attrs[attr]; })});
}
function attrSelect(node, attr, options, props = {}, then = null) {
  const select = h('select', {'data-attr': attr, ...props,
    onchange: e => edit(() => {
      if (e.target.value) node.attrs[attr] = e.target.value; else delete node.attrs[attr];
      if (then && e.target.value) then(node, e.target.value);
    })},
  ...options.map(o => h('option', {value: o, selected: (node.attrs[attr] || '') === o}, o || '—')));
  return select;
}
// Rows of one child tag of a parent: one input per column, a remove button, an add button.
function rows(parent, tags, columns, {order = null, fresh = null, title = null} = {}) {
  const list = h('div', {class: 'rows'});
  const items = parent.children.filter(c => tags.includes(c.tag));
  for (const item of items) {
    const cells = [];
    if (tags.length > 1) cells.push(h('select', {'data-attr': 'tag', onchange: e => edit(() => { item.tag = e.target.value; })},
      ...tags.map(t => h('option', {value: t, selected: item.tag === t}, t))));
    for (const col of columns) {
      if (col.options) cells.push(attrSelect(item, col.attr, typeof col.options === 'function' ? col.options() : col.options,
        {title: col.label}, col.then));
      else if (col.check) cells.push(h('label', {}, h('input', {type: 'checkbox', 'data-attr': col.attr, checked: item.attrs[col.attr] === 'true',
        onchange: e => edit(() => { if (e.target.checked) item.attrs[col.attr] = 'true'; else delete item.attrs[col.attr]; })}), col.label));
      else if (col.rename) cells.push(nameInput(item, col.rename));
      else cells.push(attrInput(item, col.attr, {placeholder: col.label, class: col.class || ''}));
    }
    cells.push(h('button', {class: 'small', title: 'remove', onclick: () => edit(() => remove(parent, item))}, '×'));
    list.append(h('div', {class: 'row'}, cells));
  }
  const add = () => edit(() => {
    attach(parent);
    const node = fresh ? fresh() : el(tags[0]);
    if (order) {
      const rank = order.indexOf(node.tag);
      const at = parent.children.findIndex(c => order.indexOf(c.tag) > rank);
      if (at < 0) parent.children.push(node); else parent.children.splice(at, 0, node);
    } else parent.children.push(node);
  });
  list.append(h('button', {class: 'small', 'data-add': tags[0], onclick: add}, `+ ${title || tags[0]}`));
  return list;
}
// A predicate chosen for a fact of the workflow fills in its arguments as variables named after the
// predicate's parameters (?robot ?patient), to be renamed if two differ; a problem's facts name
// objects, which only the therapist knows.
const withVariables = (item, name) => {
  if (item.attrs.args) return;
  const signature = kids(child(S.tree, 'predicates'), 'predicate').find(p => p.attrs.name === name);
  const params = signature ? kids(signature, 'param').map(p => `?${p.attrs.name}`) : [];
  if (params.length) item.attrs.args = params.join(' ');
};
const predicateColumn = variables => ({attr: 'predicate', options: () => ['', ...predicateNames()], label: 'predicate',
  then: variables ? withVariables : null});
const factColumns = (negation = true, objects = false) => [predicateColumn(!objects),
  {attr: 'args', label: objects ? 'objects (nao p1)' : 'args (?x ?y)'},
  ...(negation ? [{attr: 'negated', check: true, label: 'not'}] : [])];
const effectColumns = () => [predicateColumn(true), {attr: 'args', label: 'args (?x ?y)'}];
const field = (label, input) => h('div', {class: 'field'}, h('label', {}, label), input);

function renderInspector() {
  const panel = document.getElementById('inspector');
  panel.replaceChildren();
  // Nothing selected: what the tab shows (an event's tab, its event; the nominal flow's, the flow).
  const key = S.selected || (S.tab.startsWith('event:') ? S.tab : null);
  const node = key ? nodeFor(key) : null;
  if (!node) { panel.append(...workflowForm()); return; }
  const f = flags();
  const card = h('div', {class: `card selected${flagClass(f, key)}`, 'data-key': key});
  panel.append(card);
  const kind = key.slice(0, key.indexOf(':'));
  if (kind === 'state') card.append(...stateForm(node));
  else if (kind === 'action') card.append(...actionForm(node));
  else if (kind === 'island') card.append(...islandForm(node));
  else if (kind === 'event') card.append(...eventForm(node));
  else if (kind === 'corrective') card.append(...correctiveForm(node));
  else if (kind === 'loop') card.append(...loopForm(node));
  else card.append(h('p', {}, `${key}: edit it in its table.`));
  const mine = S.analysis.messages.filter(m => (m.catalogue ? `catalogue:${m.catalogue}` : keyOfPath(m.path)) === key);
  for (const m of mine) card.append(h('div', {class: `message ${m.severity}`}, said(m)));
}
function workflowForm() {
  const workflow = ghost(S.tree, 'workflow', ROOT_ORDER);
  return [h('h3', {}, 'Nominal flow'),
    field('use case', attrInput(S.tree, 'name')),
    field('start state', attrSelect(workflow, 'start', ['', ...states().map(s => s.node.attrs.id)])),
    h('p', {class: 'hint'}, 'Select a state, an action (an arrow), an island or an event box to edit it. ',
      'New action: click it, then the state it starts from and the state it leads to.')];
}
// Every use of a name, so that renaming a predicate, function or type keeps the model saying the same.
const USES = {
  predicate: [['fact', 'predicate'], ['add', 'predicate'], ['delete', 'predicate'], ['enabling', 'predicate'],
    ['while-loop', 'until']],
  function: [['increase', 'function'], ['decrease', 'function'], ['assign', 'function'], ['value', 'function'],
    ['for-loop', 'counter'], ['for-loop', 'bound']],
  type: [['type', 'parent'], ['param', 'type'], ['object', 'type']],
};
function renameUses(kind, old, value) {
  const walk = node => {
    for (const [tag, attr] of USES[kind]) if (node.tag === tag && node.attrs[attr] === old) node.attrs[attr] = value;
    node.children.forEach(walk);
  };
  walk(S.tree);
}
// A name is how the diagram and the model find an element: renaming one to a name another already has
// would make the two one (and renaming it back would move the other), so the rename is refused.
function nameTaken(value, current, names, what) {
  if (value === current || !names.includes(value)) return false;
  setStatus(`there is already ${what} named '${value}': choose another name`, true);
  setTimeout(render);  // the field shows the name kept
  return true;
}
function siblingNames(node) {
  const parentOf = under => under.children.includes(node) ? under : under.children.map(parentOf).find(Boolean);
  const parent = parentOf(S.tree);
  return parent ? parent.children.filter(c => c.tag === node.tag && c !== node).map(c => c.attrs.name) : [];
}
function nameInput(node, kind) {
  return h('input', {type: 'text', value: node.attrs.name || '', 'data-attr': 'name', placeholder: 'name', onchange: e => edit(() => {
    const value = e.target.value.trim(), old = node.attrs.name;
    if (!value || nameTaken(value, old, siblingNames(node), `a ${node.tag}`)) return;
    node.attrs.name = value;
    if (old) renameUses(kind, old, value);
  })});
}
function renameState(node, value) {
  const old = node.attrs.id;
  if (!value || value === old || nameTaken(value, old, states().map(st => st.node.attrs.id), 'a state')) return;
  node.attrs.id = value;
  for (const {node: a} of actions()) { if (a.attrs.from === old) a.attrs.from = value; if (a.attrs.to === old) a.attrs.to = value; }
  for (const {node: i} of islands()) if (i.attrs['restoration-point'] === old) i.attrs['restoration-point'] = value;
  for (const {node: l} of loops()) if (l.attrs.state === old) l.attrs.state = value;
  const workflow = child(S.tree, 'workflow');
  if (workflow.attrs.start === old) workflow.attrs.start = value;
  S.selected = `state:${value}`;
}
function stateForm(node) {
  const found = findState(node.attrs.id);
  const islandOptions = ['', ...islands().map(i => islandKey(i.node))];
  const current = islandOf(found) ? islandKey(islandOf(found)) : '';
  const loop = loops().find(l => l.node.attrs.state === node.attrs.id);
  return [h('h3', {}, 'State'),
    field('id', h('input', {type: 'text', value: node.attrs.id, 'data-attr': 'id',
      onchange: e => edit(() => renameState(node, e.target.value.trim()))})),
    field('label', attrInput(node, 'label', {class: 'wide'})),
    field('island', h('select', {'data-attr': 'island', onchange: e => edit(() => {
      const target = islands().find(i => islandKey(i.node) === e.target.value);
      if ((target ? target.node : null) === islandOf(found)) return;
      moveInto(found, target ? target.node : child(S.tree, 'workflow'));
    })}, ...islandOptions.map(o => h('option', {value: o, selected: o === current}, o || '— (nominal flow)')))),
    h('h4', {}, 'facts that hold in this state'),
    rows(node, ['fact'], factColumns()),
    h('h4', {}, 'loop at this state'),
    loop ? h('p', {}, `${loop.node.tag} — select it below`, h('button', {class: 'small', onclick: () => select(`loop:${node.attrs.id}`)}, 'edit loop'))
      : h('div', {class: 'row'},
        h('button', {class: 'small', 'data-add': 'for-loop', onclick: () => addLoop(node, 'for-loop')}, '+ for-loop'),
        h('button', {class: 'small', 'data-add': 'while-loop', onclick: () => addLoop(node, 'while-loop')}, '+ while-loop')),
    h('div', {class: 'row'}, h('button', {class: 'small', onclick: () => { S.connectFrom = node.attrs.id; setStatus(`new action from ${node.attrs.id}: click the state it leads to`); }}, '+ action from here'))];
}
function addLoop(state, tag) {
  edit(() => {
    const out = actions().filter(a => a.node.attrs.from === state.attrs.id).map(a => a.node.attrs.name);
    const into = actions().filter(a => a.node.attrs.to === state.attrs.id).map(a => a.node.attrs.name);
    const attrs = tag === 'for-loop'
      ? {state: state.attrs.id, counter: functionNames()[0] || 'counter', bound: functionNames()[1] || 'bound', last: into[0] || '', exit: out[0] || ''}
      : {state: state.attrs.id, until: predicateNames()[0] || '', exit: out[0] || ''};
    child(S.tree, 'workflow').children.push(el(tag, attrs));
  });
  select(`loop:${state.attrs.id}`);
}
function actionForm(node) {
  const ids = states().map(s => s.node.attrs.id);
  const params = S.analysis.parameters[node.attrs.name] || [];
  return [h('h3', {}, 'Action'),
    field('name', h('input', {type: 'text', value: node.attrs.name, 'data-attr': 'name', onchange: e => edit(() => {
      const value = e.target.value.trim();
      if (!value || nameTaken(value, node.attrs.name, allActionNames(), 'an action')) return;
      for (const {node: l} of loops()) { for (const a of ['last', 'exit']) if (l.attrs[a] === node.attrs.name) l.attrs[a] = value; }
      const catalogue = S.catalogues.high_to_low && S.catalogues.high_to_low.actions;
      if (catalogue && catalogue[node.attrs.name]) { catalogue[value] = catalogue[node.attrs.name]; delete catalogue[node.attrs.name]; }
      node.attrs.name = value; S.selected = `action:${value}`;
    })})),
    field('from', attrSelect(node, 'from', ids)),
    field('to', attrSelect(node, 'to', ['', ...ids])),
    field('parameters', h('span', {class: 'chips', 'data-role': 'parameters'},
      params.length ? params.map(p => `?${p[0]} - ${p[1]}`).join('  ') : '(inferred when the model checks)')),
    h('p', {class: 'hint'}, 'The precondition is the state it leaves; list only what the action changes.'),
    h('h4', {}, 'effects'),
    rows(node, EFFECTS, [{attr: 'predicate', options: () => ['', ...predicateNames()], label: 'predicate (add, delete)'},
      {attr: 'function', options: () => ['', ...functionNames()], label: 'function (increase, decrease, assign)'},
      {attr: 'args', label: 'args'}, {attr: 'value', label: 'value', class: 'narrow'}],
    {fresh: () => el('add', {predicate: predicateNames()[0] || '', args: ''}), title: 'effect'})];
}
function islandForm(node) {
  const members = flow().filter(f => f.group === node && f.node.tag === 'state').map(f => f.node.attrs.id);
  return [h('h3', {}, 'Island'),
    field('name', attrInput(node, 'name')),
    field('restoration point', attrSelect(node, 'restoration-point', members)),
    h('p', {class: 'hint'}, 'Drag states into the shaded box (or choose the island in a state) to make them part of it. ',
      'After an exogenous event the session goes back to the restoration point.')];
}
function loopForm(node) {
  const names = actions().map(a => a.node.attrs.name);
  const common = [field('state', attrSelect(node, 'state', states().map(s => s.node.attrs.id))),
    field('exit action', attrSelect(node, 'exit', names))];
  if (node.tag === 'for-loop') {
    return [h('h3', {}, 'For-loop'), ...common,
      field('counter', attrSelect(node, 'counter', functionNames())),
      field('bound (static)', attrSelect(node, 'bound', functionNames())),
      field('bound args', attrInput(node, 'bound-args')),
      field('last action', attrSelect(node, 'last', names))];
  }
  return [h('h3', {}, 'While-loop'), ...common,
    field('until (sensed)', attrSelect(node, 'until', predicateNames())),
    field('until args', attrInput(node, 'until-args'))];
}
function eventForm(node) {
  const unexpected = ghost(node, 'unexpected', EVENT_ORDER);
  return [h('h3', {}, 'Exogenous event'),
    field('name', h('input', {type: 'text', value: node.attrs.name, 'data-attr': 'name', onchange: e => edit(() => {
      const value = e.target.value.trim();
      if (!value || nameTaken(value, node.attrs.name, events().map(ev => ev.attrs.name), 'an event')) return;
      node.attrs.name = value; S.selected = `event:${value}`; S.tab = `event:${value}`;
    })})),
    h('h4', {}, 'parameters'),
    rows(node, ['param'], [{attr: 'name', label: 'name'}, {attr: 'type', options: () => ['', ...typeNames()], label: 'type'}],
      {order: EVENT_ORDER}),
    h('h4', {}, 'what it changes (unexpected effects)'),
    rows(unexpected, ['add', 'delete'], effectColumns(), {title: 'change'}),
    h('h4', {}, 'corrective actions'),
    ...kids(node, 'corrective-action').map(ca => h('div', {class: 'row'}, h('button', {class: 'small', onclick: () => select(`corrective:${node.attrs.name}/${ca.attrs.name}`)}, ca.attrs.name))),
    h('button', {class: 'small', 'data-add': 'corrective-action', onclick: () => edit(() => {
      const name = uniqueName('correction', allActionNames());
      node.children.push(el('corrective-action', {name}));
      S.selected = `corrective:${node.attrs.name}/${name}`;
    })}, '+ corrective action')];
}
function allActionNames() {
  return [...actions().map(a => a.node.attrs.name), ...events().flatMap(e => kids(e, 'corrective-action').map(c => c.attrs.name))];
}
function correctiveForm(node) {
  const event = events().find(e => e.children.includes(node));
  return [h('h3', {}, `Corrective action of ${event.attrs.name}`),
    field('name', h('input', {type: 'text', value: node.attrs.name, 'data-attr': 'name', onchange: e => edit(() => {
      const value = e.target.value.trim();
      if (!value || nameTaken(value, node.attrs.name, allActionNames(), 'an action')) return;
      node.attrs.name = value; S.selected = `corrective:${event.attrs.name}/${value}`;
    })})),
    field('parameters', h('span', {class: 'chips'}, (S.analysis.parameters[node.attrs.name] || []).map(p => `?${p[0]} - ${p[1]}`).join('  '))),
    h('h4', {}, 'when (facts that must hold)'),
    rows(node, ['fact'], factColumns(), {order: ['fact', ...EFFECTS]}),
    h('h4', {}, 'effects'),
    rows(node, ['add', 'delete'], effectColumns(), {title: 'effect', order: ['fact', ...EFFECTS]})];
}

function renderTypes() {
  const panel = document.getElementById('types');
  const types = ghost(S.tree, 'types', ROOT_ORDER);
  const f = flags();
  const tree = h('div', {class: 'tree'});
  const childrenOf = parent => kids(types, 'type').filter(t => (t.attrs.parent || '') === parent);
  const branch = parent => h('ul', {}, ...childrenOf(parent).map(t => h('li', {class: flagClass(f, `type:${t.attrs.name}`)},
    t.attrs.name, childrenOf(t.attrs.name).length ? branch(t.attrs.name) : null)));
  tree.append(branch(''));
  panel.replaceChildren(h('h3', {}, 'Types'), tree, h('h4', {}, 'edit'),
    rows(types, ['type'], [{attr: 'name', label: 'name', rename: 'type'}, {attr: 'parent', options: () => ['', ...typeNames()], label: 'parent'}]));
}
function signatureCards(sectionTag, tag, kinds) {
  const parent = ghost(S.tree, sectionTag, ROOT_ORDER);
  const f = flags();
  const cards = kids(parent, tag).map(p => h('div', {class: `card${flagClass(f, `${tag}:${p.attrs.name}`)}`, 'data-key': `${tag}:${p.attrs.name}`},
    h('div', {class: 'row'}, nameInput(p, tag),
      ...kinds.map(k => h('label', {}, h('input', {type: 'radio', name: `${tag}-${p.attrs.name}`, value: k, 'data-kind': k,
        checked: p.attrs.kind === k, onchange: () => edit(() => { p.attrs.kind = k; })}), k)),
      h('label', {}, h('input', {type: 'checkbox', 'data-attr': 'persistent', checked: p.attrs.persistent === 'true',
        onchange: e => edit(() => { if (e.target.checked) p.attrs.persistent = 'true'; else delete p.attrs.persistent; })}), 'persistent'),
      h('button', {class: 'small', title: 'remove', onclick: () => edit(() => remove(parent, p))}, '×')),
    rows(p, ['param'], [{attr: 'name', label: 'param'}, {attr: 'type', options: () => ['', ...typeNames()], label: 'type'}])));
  return [...cards, h('button', {class: 'small', 'data-add': tag, onclick: () => edit(() => {
    attach(parent);
    parent.children.push(el(tag, {name: uniqueName(tag, kids(parent, tag).map(p => p.attrs.name)), kind: kinds[1] || kinds[0]}));
  })}, `+ ${tag}`)];
}
function renderPredicates() {
  document.getElementById('predicates').replaceChildren(h('h3', {}, 'Predicates'),
    h('p', {class: 'hint'}, 'sensed: the robot observes it · internal: the plan keeps track of it · static: never changes. ',
      'persistent: an internal fact that survives going back to a restoration point.'),
    ...signatureCards('predicates', 'predicate', ['sensed', 'internal', 'static']));
}
function renderFunctions() {
  document.getElementById('functions').replaceChildren(h('h3', {}, 'Functions (numbers)'),
    ...signatureCards('functions', 'function', ['internal', 'static']));
}
function renderProblems() {
  const problems = ghost(S.tree, 'problems', ROOT_ORDER);
  const f = flags();
  const cards = kids(problems, 'problem').map(p => {
    const [objects, init, goal] = PROBLEM_ORDER.map(tag => ghost(p, tag, PROBLEM_ORDER));
    return h('div', {class: `card${flagClass(f, `problem:${p.attrs.name}`)}`, 'data-key': `problem:${p.attrs.name}`},
      h('div', {class: 'row'}, attrInput(p, 'name'), h('button', {class: 'small', onclick: () => edit(() => remove(problems, p))}, '×')),
      h('h4', {}, 'objects'), rows(objects, ['object'], [{attr: 'name', label: 'name'}, {attr: 'type', options: () => ['', ...typeNames()], label: 'type'}]),
      h('h4', {}, 'initial facts'), rows(init, ['fact'], factColumns(false, true), {title: 'fact'}),
      h('h4', {}, 'initial values'), rows(init, ['value'], [{attr: 'function', options: () => ['', ...functionNames()], label: 'function'},
        {attr: 'args', label: 'objects (e1)'}, {attr: 'value', label: 'value', class: 'narrow'}], {title: 'value', fresh: () => el('value', {value: '0'})}),
      h('h4', {}, 'goals'), rows(goal, ['fact'], factColumns(true, true), {title: 'goal'}));
  });
  document.getElementById('problems').replaceChildren(h('h3', {}, 'Problems'), ...cards,
    h('button', {class: 'small', 'data-add': 'problem', onclick: () => edit(() => {
      attach(problems);
      problems.children.push(el('problem', {name: uniqueName('problem', kids(problems, 'problem').map(p => p.attrs.name))},
        [el('objects'), el('init'), el('goal')]));
    })}, '+ problem'));
}
function renderCatalogue() {
  const panel = document.getElementById('catalogue');
  const f = flags();
  const name = S.tree.attrs.name;
  const robotActions = allActionNames();
  const high = S.catalogues.high_to_low || null, low = S.catalogues.low_to_high || null;
  const highCard = h('div', {class: `card${flagClass(f, 'catalogue:high_to_low')}`, 'data-key': 'catalogue:high_to_low'},
    h('h3', {}, 'highToLow: what the robot does for each action'));
  for (const action of robotActions) {
    const entry = high && high.actions && high.actions[action];
    const commands = entry ? entry.commands || [] : [];
    const params = (S.analysis.parameters[action] || []).map(p => p[0]);
    const box_ = h('div', {class: 'card', 'data-action': action}, h('b', {}, action), ' ',
      h('span', {class: 'chips'}, params.map(p => `{${p}}`).join(' ')));
    commands.forEach((c, i) => box_.append(h('div', {class: 'row'},
      h('input', {type: 'text', value: c.command || '', placeholder: 'command', 'data-attr': 'command',
        onchange: e => editCatalogue(() => { c.command = e.target.value.trim(); })}),
      h('textarea', {placeholder: 'arguments, one per line', 'data-attr': 'args',
        onchange: e => editCatalogue(() => { c.args = e.target.value.split('\n').map(s => s.trim()).filter(Boolean); })},
      (c.args || []).join('\n')),
      h('button', {class: 'small', onclick: () => editCatalogue(() => { commands.splice(i, 1); if (!commands.length) delete high.actions[action]; })}, '×'))));
    box_.append(h('button', {class: 'small', 'data-add': 'command', onclick: () => editCatalogue(() => {
      const cat = S.catalogues.high_to_low || (S.catalogues.high_to_low = {format: 1, domain: name, default: 'identity', actions: {}});
      cat.actions = cat.actions || {};
      const item = cat.actions[action] || (cat.actions[action] = {parameters: params, commands: []});
      item.commands.push({command: action, args: []});
    })}, '+ command'));
    if (!commands.length) box_.append(h('span', {class: 'hint'}, ' sent as it is (identity)'));
    highCard.append(box_);
  }
  const sensed = kids(child(S.tree, 'predicates'), 'predicate').filter(p => p.attrs.kind === 'sensed').map(p => p.attrs.name);
  const lowCard = h('div', {class: `card${flagClass(f, 'catalogue:low_to_high')}`, 'data-key': 'catalogue:low_to_high'},
    h('h3', {}, 'lowToHigh: which reading means each sensed fact'));
  for (const predicate of sensed) {
    const entry = low && low.predicates && low.predicates[predicate];
    lowCard.append(h('div', {class: 'row'}, h('b', {}, predicate), h('input', {type: 'text', value: entry ? entry.reading || '' : '',
      placeholder: `${predicate} (identity)`, 'data-predicate': predicate, onchange: e => editCatalogue(() => {
        const value = e.target.value.trim();
        const cat = S.catalogues.low_to_high || (S.catalogues.low_to_high = {format: 1, domain: name, default: 'identity', predicates: {}});
        cat.predicates = cat.predicates || {};
        if (value) cat.predicates[predicate] = {...(cat.predicates[predicate] || {}), reading: value};
        else delete cat.predicates[predicate];
      })})));
  }
  const mine = S.analysis.messages.filter(m => m.catalogue);
  panel.replaceChildren(highCard, lowCard, ...mine.map(m => h('div', {class: `message ${m.severity}`}, said(m))));
}
function editCatalogue(change) { edit(change); }

function renderMessages() {
  const list = S.analysis.messages;
  const errors = list.filter(m => m.severity === 'error').length;
  const badge = document.getElementById('message-count');
  badge.textContent = String(list.length);
  badge.className = `badge ${errors ? 'error' : list.length ? '' : 'ok'}`;
  const panel = document.getElementById('messages');
  panel.replaceChildren(h('h3', {}, list.length ? 'Checks' : 'Checks: no errors, no warnings'),
    ...list.map(m => h('div', {class: `message ${m.severity}`, 'data-key': m.catalogue ? `catalogue:${m.catalogue}` : keyOfPath(m.path),
      onclick: () => goTo(m)}, said(m) + (m.target ? ` (${m.target} target)` : ''))));
}
function goTo(message) {
  if (message.catalogue) { showPanel('catalogue'); return; }
  const key = keyOfPath(message.path);
  const kind = key.slice(0, key.indexOf(':'));
  const tables = {predicate: 'predicates', function: 'functions', type: 'types', problem: 'problems'};
  if (tables[kind]) {
    showPanel(tables[kind]);
    const card = document.querySelector(`#${tables[kind]} [data-key="${CSS.escape(key)}"]`);
    if (card) { card.classList.add('selected'); card.scrollIntoView({block: 'center'}); }
    return;
  }
  select(key.includes(':') ? key : null);
}
function select(key) {
  S.selected = key;
  if (key && (key.startsWith('event:') || key.startsWith('corrective:'))) {
    const eventName = key.startsWith('event:') ? key.slice(6) : key.slice(11).split('/')[0];
    S.tab = `event:${eventName}`;
  } else if (key && S.tab !== 'flow') S.tab = 'flow';
  render();
  showPanel('inspector');
}

function renderPlan() {
  const panel = document.getElementById('plan-panel');
  if (!S.plan) return;
  const bookkeeping = name => /^restore-island-\d+$|^resume-nominal-flow$/.test(name);
  panel.replaceChildren(h('h3', {}, S.plan.solved ? `Plan: ${S.plan.steps.length} steps (${S.plan.engine}, ${S.plan.seconds} s)` : `No plan: ${S.plan.why || S.plan.status}`),
    ...S.plan.steps.map((s, i) => h('div', {class: `plan-step${i === S.planStep ? ' active' : ''}${bookkeeping(s.action) ? ' bookkeeping' : ''}`,
      'data-step': i, onclick: () => { S.planStep = i; showStep(s); }}, `${i + 1}. (${[s.action, ...s.args].join(' ')})`)));
}
function showStep(step) {
  const corrective = events().find(e => kids(e, 'corrective-action').some(c => c.attrs.name === step.action));
  S.tab = corrective ? `event:${corrective.attrs.name}` : 'flow';
  S.selected = null;
  render();
  const shown = cy.$('.plan-current');
  if (shown.length) cy.animate({center: {eles: shown}, duration: 200});
}

function renderTabs() {
  const nav = document.getElementById('canvas-tabs');
  const tab = (id, label, cls = '') => h('button', {class: `${cls}${S.tab === id ? ' active' : ''}`, 'data-tab': id,
    onclick: () => { S.tab = id; S.selected = null; render(true); }}, label);
  const sensed = S.live.view && S.live.view.event ? S.live.view.event.split(' ')[0] : null;
  nav.replaceChildren(tab('flow', 'Nominal flow'), ...events().map(e => tab(`event:${e.attrs.name}`, `⚡ ${e.attrs.name}`,
    `event-tab${sensed === e.attrs.name ? ' live-event' : ''}`)),
    tab('pddl', 'PDDL'));
}
function renderPddl() {
  const target = document.getElementById('pddl-target').value;
  const files = S.analysis.pddl[target] || {};
  const problems = Object.keys(files).filter(n => n.startsWith('problem'));
  const chooser = document.getElementById('pddl-problem');
  const chosen = chooser.value;
  chooser.replaceChildren(...problems.map(n => h('option', {value: n, selected: n === chosen}, n)));
  const problem = chooser.value || problems[0];
  document.getElementById('pddl-domain').textContent = files['domain.pddl'] || `the ${target} target does not compile: see Checks`;
  document.getElementById('pddl-problem-title').textContent = problem || 'problem';
  document.getElementById('pddl-problem-text').textContent = files[problem] || '';
}

function render(fit = false) {
  document.getElementById('title').textContent = `${S.tree.attrs.name || 'use case'} — ${S.file || 'new, not saved yet'}`;
  renderTabs();
  const pddl = S.tab === 'pddl';
  document.getElementById('cy-area').hidden = pddl;
  document.getElementById('pddl-view').hidden = !pddl;
  if (pddl) renderPddl(); else { cy.resize(); drawCanvas(fit); }
  renderInspector(); renderTypes(); renderPredicates(); renderFunctions(); renderProblems(); renderCatalogue();
  renderMessages(); renderPlan(); renderRun(); renderEventButtons();
  const problem = document.getElementById('problem');
  const chosen = problem.value;
  problem.replaceChildren(...kids(child(S.tree, 'problems'), 'problem').map(p => h('option', {selected: p.attrs.name === chosen}, p.attrs.name)));
  document.getElementById('undo').disabled = !S.undo.length;
  document.getElementById('redo').disabled = !S.redo.length;
}
function showPanel(id) {
  if (id === 'run-panel') refreshRuns();
  for (const b of document.querySelectorAll('#side-tabs button')) b.classList.toggle('active', b.dataset.panel === id);
  for (const p of document.querySelectorAll('#side .panel')) p.hidden = p.id !== id;
}

// ---- the toolbar ---------------------------------------------------------------------------------
function newState() {
  const taken = states().map(s => s.node.attrs.id);
  const id = uniqueName('state', taken);
  const placed = cy.nodes('.state');  // right of the rightmost state, so that no two boxes overlap
  const x = placed.length ? placed.boundingBox().x2 + 160 : 100;
  const y = placed.length ? (placed.boundingBox().y1 + placed.boundingBox().y2) / 2 : 100;
  edit(() => {
    const island = S.selected && S.selected.startsWith('island:') ? nodeFor(S.selected) : null;
    const node = el('state', {id, x: String(Math.round(x)), y: String(Math.round(y))});
    (island || section('workflow')).children.push(node);
    if (!section('workflow').attrs.start) section('workflow').attrs.start = id;
  });
  select(`state:${id}`);
}
function connect(fromId, toId) {
  const name = uniqueName('action', allActionNames());
  edit(() => {
    const from = findState(fromId);  // an action goes where the state it leaves is (island, enabling group)
    from.parent.children.push(el('action', {name, from: fromId, to: toId}));
  });
  S.connectFrom = null;
  select(`action:${name}`);
}
function newIsland() {
  const state = S.selected && S.selected.startsWith('state:') ? findState(S.selected.slice(6)) : null;
  if (!state) { setStatus('select the state that will be the island\'s restoration point first', true); return; }
  const name = uniqueName('island', islands().map(i => islandKey(i.node)));
  edit(() => {
    const island = el('island', {name, 'restoration-point': state.node.attrs.id});
    const workflow = section('workflow');
    workflow.children.splice(workflow.children.indexOf(state.group || state.node) + 1, 0, island);
    moveInto(state, island);
  });
  select(`island:${name}`);
}
function newEvent() {
  const name = uniqueName('event', events().map(e => e.attrs.name));
  const sensed = kids(child(S.tree, 'predicates'), 'predicate').find(p => p.attrs.kind === 'sensed');
  edit(() => {
    section('events').children.push(el('event', {name}, [
      el('unexpected', {}, [el('add', {predicate: sensed ? sensed.attrs.name : '', args: ''})]),
      el('corrective-action', {name: uniqueName('correction', allActionNames())})]));
  });
  select(`event:${name}`);
}
function deleteSelected() {
  const key = S.selected;
  if (!key) return;
  edit(() => {
    const kind = key.slice(0, key.indexOf(':')), node = nodeFor(key);
    if (!node) return;
    const owner = (n) => [S.tree, ...flow().map(f => f.node), ...events()].find(p => p.children.includes(n)) || section('workflow');
    if (kind === 'state') {
      const workflow = section('workflow');
      if (workflow.attrs.start === node.attrs.id) delete workflow.attrs.start;
      const gone = actions().filter(({node: a}) => a.attrs.from === node.attrs.id || a.attrs.to === node.attrs.id);
      for (const {node: a, parent} of gone) remove(parent, a);
      for (const {node: l, parent} of loops()) if (l.attrs.state === node.attrs.id) remove(parent, l);
      // an action cannot stay without its state: said, so nothing goes unnoticed (Undo brings all back)
      S.done = `deleted state ${node.attrs.id}` + (gone.length ? ` and its action(s) ${gone.map(g => g.node.attrs.name).join(', ')}`
                                                                  : '') + ' (Undo brings them back)';
    }
    if (kind === 'island') {  // its states and actions stay, in the nominal flow
      const workflow = section('workflow');
      const at = workflow.children.indexOf(node);
      workflow.children.splice(at, 1, ...node.children);
      return;
    }
    remove(owner(node), node);
    if (kind === 'event') S.tab = 'flow';
  });
  S.selected = null;
  render();
}
async function save() {
  let fileName;
  if (!S.file) {
    fileName = prompt('File name for the new use case (saved in the folder pelea edit was started in):', `${S.tree.attrs.name || 'use-case'}.xml`);
    if (!fileName) return;
  }
  const sent = snapshot();  // what is saved: an edit made while the answer comes stays unsaved
  let answer = await api('/api/save', {tree: S.tree, catalogues: S.catalogues, file_name: fileName});
  if (answer && answer.conflict) {
    if (!confirm(`${answer.error}\n\nOK: save anyway. Cancel: keep the file; reload the page to see it.`)) {
      setStatus(answer.error, true);
      return;
    }
    answer = await api('/api/save', {tree: JSON.parse(sent).tree, catalogues: S.catalogues, file_name: fileName, force: true});
  }
  if (!answer) return;
  S.file = answer.file; S.analysis = answer.analysis; S.saved = sent;
  render();
  summarize();
  setStatus(`saved ${answer.saved.join(', ')} in ${answer.folder}` + (S.analysis.messages.some(m => m.severity === 'error') ? ' (with errors: see Checks)' : ''));
}
async function plan() {
  const problem = document.getElementById('problem').value;
  setStatus('planning…');
  const answer = await api('/api/plan', {tree: S.tree, catalogues: S.catalogues, problem, target: 'numeric'});
  if (!answer) return;
  S.plan = answer; S.planStep = null;
  render();
  showPanel('plan-panel');
  setStatus(answer.solved ? `plan found: ${answer.steps.length} steps` : `no plan: ${answer.why || answer.status}`, !answer.solved);
}
async function exportPddl() {
  const target = document.getElementById('pddl-target').value;
  const answer = await api('/api/export', {tree: S.tree, catalogues: S.catalogues, target});
  if (answer) document.getElementById('export-status').textContent = `written to ${answer.folder}: ${answer.written.join(', ')}`;
}

// ---- a running session on the diagram -------------------------------------------------------------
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
function paintLive() {
  const v = S.live.view;
  if (!v || !cy) return;
  cy.batch(() => {
    cy.elements().removeClass('live-done live-running live-state live-island live-event');
    if (!v.outcome && !S.live.replay) cy.elements().removeClass('plan-current');
    for (const name of v.done) {
      cy.getElementById(`action:${name}`).addClass('live-done');
      cy.$(`node.corrective[id $= "/${name}"]`).addClass('live-done');
    }
    if (v.running) {
      cy.getElementById(`action:${v.running}`).addClass('live-running');
      cy.$(`node.corrective[id $= "/${v.running}"]`).addClass('live-running');
    }
    if (v.state) {
      cy.getElementById(`state:${v.state}`).addClass('live-state');
      const found = findState(v.state);
      const island = found ? islandOf(found) : null;
      if (island) cy.getElementById(`island:${islandKey(island)}`).addClass('live-island');
    }
    if (v.event) cy.getElementById(`event:${v.event.split(' ')[0]}`).addClass('live-event');
  });
}
// The session's place (the action in flight, else the state reached) kept in view: out of view,
// the diagram is moved to it, at the zoom the therapist chose.
function followLive() {
  const here = cy.$('edge.live-running, node.corrective.live-running');
  const place = here.nonempty() ? here : cy.$('node.live-state');
  if (place.empty()) return;
  const box = place.boundingBox(), view = cy.extent();
  if (box.x1 >= view.x1 && box.x2 <= view.x2 && box.y1 >= view.y1 && box.y2 <= view.y2) return;
  cy.stop();
  cy.animate({center: {eles: place}, duration: 150});
}
function liveChanged() {
  const records = S.live.replay ? S.live.replay.records.slice(0, S.live.replay.at) : S.live.records;
  const ended = S.live.view && S.live.view.outcome;
  S.live.view = sessionView(records);
  if (S.live.view.outcome && !ended && !S.live.replay) {
    refreshRuns();  // the finished run can be replayed now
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
  scheduleTimeline();
}
let timelineTimer = null;
function scheduleTimeline() {
  clearTimeout(timelineTimer);
  timelineTimer = setTimeout(async () => {
    const replay = S.live.replay;
    const box = document.getElementById('timeline');
    const width = Math.max(600, Math.round(document.getElementById('canvas-area').clientWidth) - 20);
    const query = replay ? `run=${encodeURIComponent(replay.run)}&upto=${replay.at}&` : '';
    const response = await fetch(`/api/timeline?${query}width=${width}`).catch(() => null);
    if (!response || !response.ok) return;
    box.innerHTML = await response.text();
    box.hidden = false;
    cy.resize();
  }, 300);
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
function renderRun() {
  const v = S.live.view;
  const status = document.getElementById('run-status');
  if (S.live.replay) {
    status.textContent = `replaying ${S.live.replay.run}: record ${S.live.replay.at} of ${S.live.replay.records.length}`;
    status.className = 'live';
  } else if (S.live.session) {
    const outcome = v && v.outcome ? ` — ${v.outcome}` : '';
    status.textContent = `session ${S.live.session}: ${v ? v.phase || 'starting' : 'starting'}${outcome}` +
      (v && v.replan ? `\nlast replan: ${v.replan}` : '') + (v && v.failed ? `\nlast failure: ${v.failed}` : '');
    status.className = v && v.outcome ? (v.outcome === 'goal-reached' ? 'goal' : 'failed') : 'live';
  }
  const planBox = document.getElementById('run-plan');
  if (!v || !v.plan.length) { planBox.replaceChildren(h('p', {class: 'hint'}, 'no plan yet')); return; }
  planBox.replaceChildren(...v.plan.map((step, i) => h('div', {class: `plan-step${v.doneSteps.has(i) ? ' done' : ''}${v.running === step.name && v.runningIndex === i ? ' running' : ''}`},
    `${i + 1}. (${[step.name, ...(step.args || [])].join(' ')})`)));
}
// The event buttons change with the model, not with each message: a button pressed while the
// session talks stays the same button, with the objects chosen for it.
function renderEventButtons() {
  const eventsBox = document.getElementById('run-events');
  eventsBox.replaceChildren(...events().map(e => {
    const selects = kids(e, 'param').map(p => h('select', {'data-param': p.attrs.name},
      ...objectsOfType(p.attrs.type).map(o => h('option', {value: o}, o))));
    return h('div', {class: 'event-row row'}, h('button', {'data-inject': e.attrs.name, onclick: () => inject(e.attrs.name, selects)},
      `⚡ ${e.attrs.name}`), ...selects);
  }));
}
async function inject(name, selects) {
  const answer = await api('/api/run/inject', {event: name, args: selects.map(s => s.value)});
  if (answer) setStatus(answer.message);
}
async function runStart() {
  if (snapshot() !== S.saved) { setStatus('save the use case first: the session runs the saved model', true); return; }
  setStatus('starting the session…');
  const settings = document.getElementById('run-settings').value.split('\n').map(x => x.trim()).filter(Boolean);
  const answer = await api('/api/run/start', {problem: document.getElementById('problem').value,
    target: document.getElementById('run-target').value, settings});
  if (answer) { setStatus(`session ${answer.session} started`); connectLive(); }
}
async function runAttach() {
  const answer = await api('/api/run/attach', {});
  if (answer) { setStatus(`attached to ${answer.session}`); connectLive(); }
}
async function runStop() {
  const answer = await api('/api/run/stop', {});
  if (answer) setStatus(answer.message);
}
async function refreshRuns() {
  const answer = await api('/api/runs');
  if (!answer) return;
  const select = document.getElementById('replay-run');
  select.replaceChildren(...answer.runs.map(r => h('option', {value: r}, r)));
  if (answer.attached) connectLive();
}
async function replayLoad() {
  const run = document.getElementById('replay-run').value;
  if (!run) return;
  const answer = await api(`/api/trace?run=${encodeURIComponent(run)}`);
  if (!answer) return;
  const slider = document.getElementById('replay-slider');
  S.live.replay = {run, records: answer.records, at: answer.records.length};
  S.live.session = null;
  slider.max = String(answer.records.length); slider.value = slider.max; slider.disabled = false;
  liveChanged();
}
function replayMove() {
  if (!S.live.replay) return;
  S.live.replay.at = +document.getElementById('replay-slider').value;
  const record = S.live.replay.records[S.live.replay.at - 1];
  const start = S.live.replay.records.length ? S.live.replay.records[0].t : 0;
  document.getElementById('replay-at').textContent = record ? `${(record.t - start).toFixed(2)} s` : '';
  liveChanged();
}

async function start() {
  cy = cytoscape({container: document.getElementById('cy'), style: STYLE, maxZoom: 2.5, minZoom: 0.1, boxSelectionEnabled: false});
  cy.on('viewport add remove position', showViewHint);
  cy.on('tap', 'node, edge', e => {
    const id = e.target.id();
    if (S.connectFrom !== null && id.startsWith('state:')) {
      if (S.connectFrom === '') { S.connectFrom = id.slice(6); setStatus(`new action from ${S.connectFrom}: click the state it leads to`); return; }
      connect(S.connectFrom, id.slice(6));
      return;
    }
    if (/^(state|action|island|event|corrective):/.test(id)) select(id);
  });
  cy.on('tap', e => { if (e.target === cy) { S.selected = null; S.connectFrom = null; render(); } });
  cy.on('dragfree', 'node.state', e => dropped(e.target));
  cy.on('dragfree', 'node.corrective', e => edit(() => {
    const node = nodeFor(e.target.id());
    node.attrs.x = String(Math.round(e.target.position('x'))); node.attrs.y = String(Math.round(e.target.position('y')));
  }));
  document.getElementById('undo').onclick = undo;
  document.getElementById('redo').onclick = redo;
  document.getElementById('new-state').onclick = newState;
  document.getElementById('new-action').onclick = () => { S.connectFrom = ''; setStatus('new action: click the state it starts from'); };
  document.getElementById('new-island').onclick = newIsland;
  document.getElementById('new-event').onclick = newEvent;
  document.getElementById('delete').onclick = deleteSelected;
  document.getElementById('fit').onclick = fitView;
  document.getElementById('layout').onclick = () => { runLayout(); keepLayout(); };
  document.getElementById('save').onclick = save;
  document.getElementById('plan').onclick = plan;
  document.getElementById('export').onclick = exportPddl;
  document.getElementById('run-start').onclick = runStart;
  document.getElementById('run-attach').onclick = runAttach;
  document.getElementById('run-stop').onclick = runStop;
  document.getElementById('replay-load').onclick = replayLoad;
  document.getElementById('replay-slider').oninput = replayMove;
  document.getElementById('pddl-target').onchange = renderPddl;
  document.getElementById('pddl-problem').onchange = renderPddl;
  for (const b of document.querySelectorAll('#side-tabs button')) b.onclick = () => showPanel(b.dataset.panel);
  document.addEventListener('keydown', e => {
    const typing = ['INPUT', 'TEXTAREA', 'SELECT'].includes(document.activeElement.tagName);
    if ((e.ctrlKey || e.metaKey) && e.key === 'z' && !typing) { e.preventDefault(); undo(); }
    if ((e.ctrlKey || e.metaKey) && (e.key === 'y' || (e.shiftKey && e.key === 'Z')) && !typing) { e.preventDefault(); redo(); }
    if ((e.key === 'Delete' || e.key === 'Backspace') && !typing) deleteSelected();
  });
  window.addEventListener('beforeunload', e => { if (snapshot() !== S.saved) e.preventDefault(); });
  const answer = await api('/api/model');
  if (!answer) return;
  S.tree = answer.tree; S.catalogues = answer.catalogues || {}; S.analysis = answer.analysis; S.file = answer.file;
  S.saved = snapshot();
  render(true);
  summarize();
  await refreshRuns();
  document.body.dataset.ready = 'true';
}
start();
