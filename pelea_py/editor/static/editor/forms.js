// The pieces the side panels are built of: h() makes an element, and the inputs, selects and rows that
// are each bound to an attribute of the tree (a change is an edit); with the renames that keep every use
// of a name the same.

import {S} from './state.js';
import {actions, attach, child, el, events, findState, kids, predicateNames, remove} from './tree.js';
import {edit, redraw, setStatus} from './edits.js';

export function h(tag, props = {}, ...content) {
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
export function attrInput(node, attr, props = {}) {
  return h('input', {type: 'text', value: node.attrs[attr] || '', 'data-attr': attr, ...props,
    onchange: e => edit(() => { const v = e.target.value.trim(); if (v) node.attrs[attr] = v; else delete node.attrs[attr]; })});
}
export function attrSelect(node, attr, options, props = {}, then = null) {
  const select = h('select', {'data-attr': attr, ...props,
    onchange: e => edit(() => {
      if (e.target.value) node.attrs[attr] = e.target.value; else delete node.attrs[attr];
      if (then && e.target.value) then(node, e.target.value);
    })},
  ...options.map(o => h('option', {value: o, selected: (node.attrs[attr] || '') === o}, o || '—')));
  return select;
}
// Rows of one child tag of a parent: one input per column, a remove button, an add button.
export function rows(parent, tags, columns, {order = null, fresh = null, title = null} = {}) {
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
// A predicate chosen for a fact or an effect fills in its arguments, unless those written fit it: an
// effect takes its action's own variables by type (greeted ?r ?c in an action of ?r ?c), else — and a
// state's fact always — variables named after the predicate's parameters (?robot ?patient), to be
// renamed if two differ; a problem's facts name objects, which only the therapist knows.
export const fillArguments = (item, name) => {
  const arity = parametersOf(name).length;
  const given = (item.attrs.args || '').split(/\s+/).filter(Boolean);
  if (given.length === arity && arity) return;
  if (!arity) { delete item.attrs.args; return; }
  const action = ownerOf(item);
  const own = action ? (S.analysis.parameters[action.attrs.name] || variablesOf(action.attrs.from)) : [];
  item.attrs.args = argumentsFor(name, own).join(' ');
};
const parametersOf = name => {
  const signature = kids(child(S.tree, 'predicates'), 'predicate').find(p => p.attrs.name === name);
  return signature ? kids(signature, 'param') : [];
};
// The action (or corrective action) an effect belongs to; none for a state's fact.
const ownerOf = item => [...actions().map(a => a.node), ...events().flatMap(e => kids(e, 'corrective-action'))]
  .find(a => a.children.includes(item)) || null;
// The arguments of predicate ``name`` from variables [[name, type], ...]: the one variable of a
// parameter's type, else one named after the parameter.
export function argumentsFor(name, own) {
  return parametersOf(name).map(param => {
    const same = own.filter(([, type]) => type === param.attrs.type);
    return same.length === 1 ? `?${same[0][0].replace(/^\?/, '')}` : `?${param.attrs.name}`;
  });
}
// The variables of a state's facts, [[name, type], ...], typed by the predicates' parameters.
export function variablesOf(stateId) {
  const found = findState(stateId), seen = new Map();
  const signatures = kids(child(S.tree, 'predicates'), 'predicate');
  for (const fact of found ? kids(found.node, 'fact') : []) {
    const params = kids(signatures.find(p => p.attrs.name === fact.attrs.predicate) || {children: []}, 'param');
    (fact.attrs.args || '').split(/\s+/).forEach((arg, i) => {
      if (arg.startsWith('?') && params[i] && !seen.has(arg)) seen.set(arg, params[i].attrs.type);
    });
  }
  return [...seen].map(([variable, type]) => [variable.slice(1), type]);
}
const predicateColumn = variables => ({attr: 'predicate', options: () => ['', ...predicateNames()], label: 'predicate',
  then: variables ? fillArguments : null});
export const factColumns = (negation = true, objects = false) => [predicateColumn(!objects),
  {attr: 'args', label: objects ? 'objects (nao p1)' : 'args (?x ?y)'},
  ...(negation ? [{attr: 'negated', check: true, label: 'not'}] : [])];
export const effectColumns = () => [predicateColumn(true), {attr: 'args', label: 'args (?x ?y)'}];
export const field = (label, input) => h('div', {class: 'field'}, h('label', {}, label), input);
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
export function nameTaken(value, current, names, what) {
  if (value === current || !names.includes(value)) return false;
  setStatus(`there is already ${what} named '${value}': choose another name`, true);
  setTimeout(redraw);  // the field shows the name kept
  return true;
}
function siblingNames(node) {
  const parentOf = under => under.children.includes(node) ? under : under.children.map(parentOf).find(Boolean);
  const parent = parentOf(S.tree);
  return parent ? parent.children.filter(c => c.tag === node.tag && c !== node).map(c => c.attrs.name) : [];
}
export function nameInput(node, kind) {
  return h('input', {type: 'text', value: node.attrs.name || '', 'data-attr': 'name', placeholder: 'name', onchange: e => edit(() => {
    const value = e.target.value.trim(), old = node.attrs.name;
    if (!value || nameTaken(value, old, siblingNames(node), `a ${node.tag}`)) return;
    node.attrs.name = value;
    if (old) renameUses(kind, old, value);
  })});
}
