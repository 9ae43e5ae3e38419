// Where each message belongs: the key of the element a tree node belongs to ("state:ID", "action:NAME",
// "corrective:EVENT/NAME", ...), what is selected, flagged and shown, and back from a key to its node.

import {S} from './state.js';
import {child, events, findAction, findState, islandKey, islands, kids, loops} from './tree.js';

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
export function keyOfPath(path) {
  let node = S.tree; const ancestors = [];
  for (const index of path || []) {
    const next = node.children[index];
    if (!next) break;
    ancestors.push(node); node = next;
  }
  return keyOf(node, ancestors);
}
export function flags() {
  const found = {};
  for (const m of S.analysis.messages) {
    const key = m.catalogue ? `catalogue:${m.catalogue}` : keyOfPath(m.path);
    if (found[key] !== 'error') found[key] = m.severity;
  }
  return found;
}
export const flagClass = (f, key) => (f[key] ? ` has-${f[key]}` : '');
export function nodeFor(key) {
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
