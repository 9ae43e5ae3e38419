// Drawing: the diagram (cytoscape) of the nominal flow or of one event, its style, the view it opens at,
// and what dragging a box does to the model (its position kept, a state dropped into or out of an island).

import {S} from './state.js';
import {
  actions, child, EFFECTS, events, findState, flow, islandKey, islandOf, islands, kids, loops, moveInto,
  states
} from './tree.js';
import {edit, setStatus} from './edits.js';
import {flagClass, flags, nodeFor} from './placement.js';
import {paintLive} from './session.js';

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
// A box's size from its text, as pelea draw sizes it (the layout engine is given the same sizes).
function box(id, lines, extra = {}) {
  const width = Math.max(...lines.map(l => l.length)) * 6.6 + 20;
  return {group: 'nodes', data: {id, label: lines.join('\n'), w: Math.max(70, width), h: lines.length * 15 + 20, ...extra}};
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
      const style = (S.analysis.islands || {})[node.attrs.name];  // restarts, or resumes what is persistent
      out.push({group: 'nodes', data: {id: `island:${islandKey(node)}`, label: `island ${islandKey(node)}${style ? ` · ${style}` : ''}`},
        classes: `island${flagClass(f, `island:${islandKey(node)}`)}`});
    } else if (node.tag === 'enabling') {
      out.push({group: 'nodes', data: {id: `enabling:${index}`, label: `enabled by ${node.attrs.predicate} ${node.attrs.args || ''}`.trim(),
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
      const from = byId[`state:${node.attrs.from}`];  // in the group the arrow is drawn in
      const end = {group: 'nodes', data: {id: target, label: node.attrs.to ? `? ${node.attrs.to}` : '', w: 14, h: 14,
        parent: from ? from.data.parent : undefined}, classes: 'end'};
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
export const STYLE = [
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
  // A group framed by the layout engine (see frame): its title inside the frame's top strip.
  {selector: 'node[fw]', style: {padding: 0, 'compound-sizing-wrt-labels': 'exclude',
    'min-width': e => e.data('fw'), 'min-height': e => e.data('fh'),
    'min-width-bias-left': e => `${e.data('fl')}%`, 'min-width-bias-right': e => `${100 - e.data('fl')}%`,
    'min-height-bias-top': e => `${e.data('ft')}%`, 'min-height-bias-bottom': e => `${100 - e.data('ft')}%`,
    'text-margin-y': 21}},
  {selector: 'node.end', style: {shape: 'ellipse', 'background-color': '#5b6b80', 'font-size': 9, 'text-valign': 'bottom'}},
  {selector: 'node.event', style: {'background-color': '#fff1e6', 'border-color': '#b35c00'}},
  {selector: 'node.corrective', style: {'background-color': '#fff8ec', 'border-color': '#b35c00'}},
  {selector: 'edge', style: {'curve-style': 'bezier', 'target-arrow-shape': 'triangle', width: 1.6, 'line-color': '#5b6b80',
    'target-arrow-color': '#5b6b80', label: 'data(label)', 'font-size': 11, 'text-background-color': '#fff',
    'text-background-opacity': 0.9, 'text-background-padding': 2, 'font-family': 'ui-monospace, monospace'}},
  // A self-loop (a while-loop's action, a greeting for each person) below its box, clear of it (by default
  // cytoscape draws it smaller than a wide box, hidden under it) and of the group titles above.
  // An arrow laid out by the engine follows its route, its label where the engine put it.
  {selector: 'edge[sd]', style: {'curve-style': 'segments', 'edge-distances': 'node-position',
    'segment-distances': e => e.data('sd'), 'segment-weights': e => e.data('sw'),
    'source-endpoint': e => e.data('se'), 'target-endpoint': e => e.data('te')}},
  {selector: 'edge[lmx]', style: {'text-margin-x': 'data(lmx)', 'text-margin-y': 'data(lmy)'}},
  // (its size counted from the box's centre: past the bottom of a tall box too)
  {selector: 'edge:loop', style: {'loop-direction': '180deg', 'loop-sweep': '-50deg',
    'control-point-step-size': e => e.source().height() / 2 + 40, 'text-margin-y': 2}},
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

// The nominal flow is laid out by the layout engine (pelea_py/layout: ELK, as pelea draw) unless every
// state has a place drawn by hand in the model; an event's tab is always drawn by hand (a row).
export function drawCanvas(fit = false) {
  const event = S.tab.startsWith('event:') ? events().find(e => `event:${e.attrs.name}` === S.tab) : null;
  const elements = event ? eventElements(event) : flowElements();
  const byEngine = !event && elements.some(e => e.group === 'nodes' && /\bstate\b/.test(e.classes || '') && !e.position);
  // (a layout that becomes hand-drawn, when a box is moved or made, stays where it is on the screen)
  const first = S.cy.elements().empty() || S.drawnTab !== S.tab;
  if (byEngine) {  // where each box was: a redraw waiting for the engine does not jump (a group is where
    // its boxes are)
    for (const e of elements) {
      const drawn = S.cy.getElementById(e.data.id);
      if (e.group === 'nodes' && /\b(state|end)\b/.test(e.classes || '') && drawn.nonempty()) e.position = {...drawn.position()};
    }
  } else spread(elements);
  const pan = S.cy.pan(), zoom = S.cy.zoom();
  S.cy.batch(() => { S.cy.elements().remove(); S.cy.add(elements); });
  S.drawnTab = S.tab; S.byEngine = byEngine;
  if (byEngine) layOut(elements, fit || first);
  else if (fit || first) readableView(); else { S.cy.zoom(zoom); S.cy.pan(pan); }
  if (S.selected) S.cy.getElementById(S.selected).select();
  if (!byEngine) selectedInView();
  paintLive();
}
// What was just made or chosen is in view: when its middle is out of view, the view moves to it, at
// the same zoom (one a few pixels over the edge, put there by the hand, stays where it is).
function selectedInView() {
  const chosen = S.selected ? S.cy.getElementById(S.selected) : S.cy.collection();
  if (chosen.empty()) return;
  const v = S.cy.extent(), b = chosen.boundingBox(), x = (b.x1 + b.x2) / 2, y = (b.y1 + b.y2) / 2;
  if (x < v.x1 || x > v.x2 || y < v.y1 || y > v.y2) S.cy.center(chosen);
}
// What the engine is given: the boxes (states, open ends) in the model's order, the groups and the
// arrows as pelea draw gives them, so both draw the same picture.
function diagramOf(elements) {
  const nodes = elements.filter(e => e.group === 'nodes');
  const boxes = nodes.filter(e => /\b(state|end)\b/.test(e.classes || ''));
  const groups = nodes.filter(e => /\b(island|enabling)\b/.test(e.classes || ''));
  return {
    boxes: boxes.map(e => ({id: e.data.id, w: e.data.w, h: e.data.h, group: e.data.parent || null})),
    groups: groups.map(e => ({id: e.data.id, parent: e.data.parent || null, titleW: e.data.label.length * 6.6 + 24})),
    arrows: elements.filter(e => e.group === 'edges').map(e => ({id: e.data.id, source: e.data.source,
      target: e.data.target, labelW: e.data.label.length * 6.6 + 8})),
  };
}
const laidOut = new Map();  // a diagram (as the engine is given it) -> the engine's answer
function layOut(elements, fit) {
  const diagram = diagramOf(elements), key = JSON.stringify(diagram);
  const seq = (S.layoutSeq = (S.layoutSeq || 0) + 1);
  const area = document.getElementById('cy');
  const done = laid => {
    if (seq !== S.layoutSeq) return;  // a later drawing asked for its own
    place(laid);
    if (fit) readableView();
    selectedInView();
    area.dataset.laidOut = String(seq);
    paintLive();
    showViewHint();
  };
  if (laidOut.has(key)) { done(laidOut.get(key)); return; }
  delete area.dataset.laidOut;
  window.peleaFlowLayout(window.ELK, diagram).then(laid => { laidOut.set(key, laid); done(laid); })
    .catch(error => {
      setStatus(`the diagram could not be laid out: ${error}`, true);
      area.dataset.laidOut = 'failed';
    });
}
// The engine's places and routes on the diagram: an arrow follows its route (cytoscape's segments,
// given relative to the line between the two boxes' centres), its label where the engine left room.
function place(laid) {
  // one by one and outside a batch: else a group's title stayed where the group was first drawn
  for (const [id, p] of Object.entries(laid.boxes)) S.cy.getElementById(id).position(p);
  frame(laid.groups);
  S.cy.batch(() => {
    S.cy.edges().forEach(edge => {
      const route = laid.arrows[edge.id()];
      if (!route || edge.isLoop() || route.points.length < 2) return;
      edge.data(segments(edge.source().position(), edge.target().position(), route.points));
    });
  });
  S.cy.edges('[sd]').forEach(edge => {
    const route = laid.arrows[edge.id()];
    if (!route.label) return;
    const middle = edge.midpoint();
    edge.data({lmx: route.label.x - middle.x, lmy: route.label.y - middle.y});
  });
}
// Each island and enabling group as the engine framed it (its title inside, room for its self-loops
// and the arrows routed in it): cytoscape sizes a group by what it holds, so the frame is given as a
// least size with the extra room on the sides where the frame has it. Innermost first: a group's
// frame is part of what the group around it holds.
function frame(frames) {
  const groups = S.cy.nodes('.island, .enabling').toArray().sort((a, b) => b.ancestors().length - a.ancestors().length);
  for (const group of groups) {
    const f = frames[group.id()];
    if (!f) continue;
    group.removeData('fw fh fl ft');
    const held = group.children().boundingBox({includeLabels: false, includeOverlays: false});
    const extraW = f.w - held.w, extraH = f.h - held.h;
    if (extraW < 0 || extraH < 0 || !Number.isFinite(held.w)) continue;  // the frame cannot hold it: as cytoscape draws it
    group.data({fw: f.w, fh: f.h, fl: extraW ? (100 * (held.x1 - f.x)) / extraW : 50,
      ft: extraH ? (100 * (held.y1 - f.y)) / extraH : 50});
  }
}
function segments(s, t, points) {
  const dx = t.x - s.x, dy = t.y - s.y, length2 = dx * dx + dy * dy || 1, length = Math.sqrt(length2);
  const bends = points.slice(1, -1);
  const weights = bends.map(([x, y]) => ((x - s.x) * dx + (y - s.y) * dy) / length2);
  const distances = bends.map(([x, y]) => ((y - s.y) * dx - (x - s.x) * dy) / length);
  const [x0, y0] = points[0], [x1, y1] = points[points.length - 1];
  return {sd: distances.join(' ') || '0', sw: weights.join(' ') || '0.5',
    se: `${x0 - s.x}px ${y0 - s.y}px`, te: `${x1 - t.x}px ${y1 - t.y}px`};
}
// A layout written by hand for small boxes is spread out (same arrangement, larger scale) until no
// two boxes overlap (an arrow's label fits between the boxes it joins); moving a box then keeps every
// box's position as drawn (the engine's own layout already leaves that room, so it is not spread).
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
      const gap = Math.max(30, labels[[a.data.id, b.data.id].sort().join('|')] || 0);
      const needX = (a.data.w + b.data.w) / 2 + gap, needY = (a.data.h + b.data.h) / 2 + 20;
      if (dx >= needX || dy >= needY) continue;
      scale = Math.max(scale, Math.min(dx ? needX / dx : Infinity, dy ? needY / dy : Infinity));
    }
  }
  if (scale > 1 && Number.isFinite(scale)) {
    for (const b of boxes) b.position = {x: b.position.x * Math.min(scale, 8), y: b.position.y * Math.min(scale, 8)};
  }
}
export function fitView() {  // a narrow margin: the whole of a session's flow reads at Fit
  S.cy.fit(undefined, 16);
  if (S.cy.zoom() > 1.2) { S.cy.zoom(1.2); S.cy.center(); }
}
// Below this zoom a box's text is a few pixels high: drawn, but not read.
export const READABLE_ZOOM = 0.7;
// How a diagram opens (and after Layout): all of it when its text still reads at that size; else
// its beginning at a size that reads, the rest a drag away (Fit shows all of it, on request): the
// start state in the middle of the view as far as the diagram's edges allow (no start: the top left
// corner), whichever way the flow reads. A long flow fitted whole was drawn at a third of its size.
function readableView() {
  fitView();
  if (S.cy.zoom() >= READABLE_ZOOM || S.cy.elements().empty()) return;
  const box = S.cy.elements().boundingBox(), start = S.cy.nodes('.start'), margin = 30 / READABLE_ZOOM;
  const width = S.cy.width() / READABLE_ZOOM, height = S.cy.height() / READABLE_ZOOM;
  // the view's left (top) edge: centred on the start, but not past the diagram's own edges
  const edge = (centre, size, low, high) => Math.max(low - margin, Math.min(centre - size / 2, high + margin - size));
  const left = edge(start.nonempty() ? start.position('x') : -Infinity, width, box.x1, box.x2);
  const top = edge(start.nonempty() ? start.position('y') : -Infinity, height, box.y1, box.y2);
  S.cy.zoom(READABLE_ZOOM);
  S.cy.pan({x: -left * READABLE_ZOOM, y: -top * READABLE_ZOOM});
}
// Says so when part of the diagram is out of view, so nothing drawn is missed.
export function showViewHint() {
  const view = S.cy.extent(), box = S.cy.elements().boundingBox();
  const hidden = S.cy.elements().nonempty() && (box.x1 < view.x1 - 1 || box.x2 > view.x2 + 1 || box.y1 < view.y1 - 1 ||
                                              box.y2 > view.y2 + 1);
  document.getElementById('view-hint').hidden = !hidden;
}
// Layout: the places drawn by hand are forgotten (the tab's states, or its corrective actions) and the
// engine lays the flow out again (an event's tab: its row).
export function runLayout() {
  const event = S.tab.startsWith('event:') ? events().find(e => `event:${e.attrs.name}` === S.tab) : null;
  const drawn = event ? kids(event, 'corrective-action') : states().map(s => s.node);
  S.drawnTab = null;  // the new drawing is fitted
  edit(() => drawn.forEach(node => { delete node.attrs.x; delete node.attrs.y; }));
}

// A state dropped inside an island's box joins it; dropped outside every island, it leaves its own.
export function dropped(node) {
  const id = node.id().slice('state:'.length);
  const found = findState(id);
  if (!found) return;
  const others = S.cy.nodes('.state').not(node);
  const at = node.position();  // where the hand put it: which island it was put in
  const home = islandOf(found);
  const target = islands().find(({node: island}) => {
    const box_ = S.cy.getElementById(`island:${islandKey(island)}`);
    if (!box_.length || home === island) return false;
    const bb = box_.boundingBox();
    return at.x > bb.x1 && at.x < bb.x2 && at.y > bb.y1 && at.y < bb.y2;
  });
  const p = clearOf(node, at, others);
  node.position(p);
  const current = home ? S.cy.getElementById(`island:${islandKey(home)}`) : null;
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
