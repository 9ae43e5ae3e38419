// The model as the page holds it: the XML tree the server sends ({tag, attrs, text, children}), the order
// its sections keep, and the look-ups every other module makes in it (states, actions, islands, events).
// A section missing from the model is shown as a ghost, joining the tree only when something is added to it.

import {S} from './state.js';

export const ROOT_ORDER = ['description', 'types', 'predicates', 'functions', 'workflow', 'events', 'problems'];
export const EVENT_ORDER = ['param', 'unexpected', 'corrective-action'];
export const PROBLEM_ORDER = ['objects', 'init', 'goal'];
export const EFFECTS = ['add', 'delete', 'increase', 'decrease', 'assign'];

export const el = (tag, attrs = {}, children = []) => ({tag, attrs, text: null, children});
export const kids = (node, tag) => (node ? node.children.filter(c => c.tag === tag) : []);
export const child = (node, tag) => kids(node, tag)[0] || null;
function ensure(parent, tag, order) {
  let found = child(parent, tag);
  if (found) return found;
  found = el(tag);
  const rank = order.indexOf(tag);
  const at = parent.children.findIndex(c => order.indexOf(c.tag) > rank);
  if (at < 0) parent.children.push(found); else parent.children.splice(at, 0, found);
  return found;
}
export const section = tag => ensure(S.tree, tag, ROOT_ORDER);
// What the page draws must not change the model: a missing section is shown as a ghost,
// which joins the tree only when something is added to it (attach, inside an edit).
export function ghost(parent, tag, order) {
  const found = child(parent, tag);
  if (found) return found;
  const node = el(tag);
  S.ghosts.set(node, {parent, order});
  return node;
}
export function attach(node) {
  const place = S.ghosts.get(node);
  if (!place) return;
  S.ghosts.delete(node);
  attach(place.parent);
  if (child(place.parent, node.tag)) return;
  const rank = place.order.indexOf(node.tag);
  const at = place.parent.children.findIndex(c => place.order.indexOf(c.tag) > rank);
  if (at < 0) place.parent.children.push(node); else place.parent.children.splice(at, 0, node);
}
export const remove = (parent, node) => { parent.children.splice(parent.children.indexOf(node), 1); };

// Every element of the workflow, with the group (island or enabling) it is in.
export function flow(node = child(S.tree, 'workflow'), group = null, out = []) {
  for (const c of (node ? node.children : [])) {
    out.push({node: c, parent: node, group});
    if (c.tag === 'island' || c.tag === 'enabling') flow(c, c, out);
  }
  return out;
}
export const states = () => flow().filter(f => f.node.tag === 'state');
export const actions = () => flow().filter(f => f.node.tag === 'action');
export const islands = () => flow().filter(f => f.node.tag === 'island');
export const loops = () => flow().filter(f => f.node.tag === 'for-loop' || f.node.tag === 'while-loop');
export const events = () => kids(child(S.tree, 'events'), 'event');
// The island a workflow element is in, through any enabling group between them.
export function islandOf(found) {
  for (let group = found.group; group; group = (flow().find(f => f.node === group) || {}).group) {
    if (group.tag === 'island') return group;
  }
  return null;
}
export const islandKey = (island) => island.attrs.name || `#${islands().findIndex(f => f.node === island) + 1}`;
export const findState = id => states().find(f => f.node.attrs.id === id);
export const findAction = name => actions().find(f => f.node.attrs.name === name);
export const predicateNames = () => kids(child(S.tree, 'predicates'), 'predicate').map(p => p.attrs.name);
export const functionNames = () => kids(child(S.tree, 'functions'), 'function').map(p => p.attrs.name);
export const typeNames = () => kids(child(S.tree, 'types'), 'type').map(t => t.attrs.name);
export function uniqueName(base, taken) {
  let n = 1;
  while (taken.includes(`${base}-${n}`)) n += 1;
  return `${base}-${n}`;
}
// A state joins (or leaves) a group with the actions that leave it: an action belongs with its source.
export function moveInto(found, group) {
  const leaving = actions().filter(a => a.node.attrs.from === found.node.attrs.id && a.parent === found.parent);
  for (const each of [found, ...leaving]) {
    remove(each.parent, each.node);
    group.children.push(each.node);
  }
}
export function allActionNames() {
  return [...actions().map(a => a.node.attrs.name), ...events().flatMap(e => kids(e, 'corrective-action').map(c => c.attrs.name))];
}
