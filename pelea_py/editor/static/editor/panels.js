// The side panels (the selected element's form, types, predicates, functions, problems, catalogue, checks,
// plan), the canvas tabs and the PDDL view, and render(): the whole page redrawn from the state.

import {renderGuide} from './guide.js';
import {S} from './state.js';
import {
  actions, allActionNames, attach, child, EFFECTS, el, EVENT_ORDER, events, findState, flow, functionNames,
  ghost, islandKey, islandOf, islands, kids, loops, moveInto, predicateNames, PROBLEM_ORDER, remove,
  ROOT_ORDER, states, typeNames, uniqueName
} from './tree.js';
import {edit, said, setStatus} from './edits.js';
import {flagClass, flags, keyOfPath, nodeFor} from './placement.js';
import {
  argumentsFor, attrInput, attrSelect, effectColumns, fillArguments, factColumns, field, h, nameInput, nameTaken, rows, variablesOf
} from './forms.js';
import {refreshRuns, renderEventButtons, renderRun} from './session.js';
import {drawCanvas} from './diagram.js';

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
// A new loop at a state: its exit is the one action leaving the state that never comes back to it, its
// last action the one that comes back from the round (a state the loop state reaches); when the
// drawing has no such one action, the field is left for the therapist to choose. A while-loop waits
// for a sensed fact: only those are offered.
function addLoop(state, tag) {
  const id = state.attrs.id, all = actions().map(a => a.node);
  const reach = from => {
    const seen = new Set([from]), todo = [from];
    while (todo.length) {
      const here = todo.pop();
      for (const a of all) if (a.attrs.from === here && a.attrs.to && !seen.has(a.attrs.to)) { seen.add(a.attrs.to); todo.push(a.attrs.to); }
    }
    return seen;
  };
  const round = reach(id);
  const only = list => (list.length === 1 ? list[0].attrs.name : '');
  const exit = only(all.filter(a => a.attrs.from === id && a.attrs.to !== id && !reach(a.attrs.to || '').has(id)));
  const last = only(all.filter(a => a.attrs.to === id && round.has(a.attrs.from)));
  edit(() => {
    const attrs = tag === 'for-loop'
      ? {state: id, counter: functionNames()[0] || 'counter', bound: functionNames()[1] || 'bound', last, exit}
      : {state: id, until: sensedPredicateNames()[0] || '', exit};
    child(S.tree, 'workflow').children.push(el(tag, attrs));
  });
  select(`loop:${id}`);
}
// A new effect of an action names a predicate and its arguments (an effect with none was an error at
// once): for each of the predicate's parameters, the action's own variable of that type when it has
// exactly one, else a variable named after the parameter, as a state's new fact has.
function freshEffect(action) {
  const predicate = predicateNames()[0] || '';
  // as compiled, else (a model that does not compile yet) as the facts of the state the action leaves type them
  const args = argumentsFor(predicate, S.analysis.parameters[action.attrs.name] || variablesOf(action.attrs.from));
  const effect = el('add', {predicate});
  if (args.length) effect.attrs.args = args.join(' ');
  return effect;
}
function sensedPredicateNames() {
  return kids(child(S.tree, 'predicates'), 'predicate').filter(p => p.attrs.kind === 'sensed').map(p => p.attrs.name);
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
    rows(node, EFFECTS, [{attr: 'predicate', options: () => ['', ...predicateNames()], label: 'predicate (add, delete)',
      then: fillArguments},
      {attr: 'function', options: () => ['', ...functionNames()], label: 'function (increase, decrease, assign)'},
      {attr: 'args', label: 'args'}, {attr: 'value', label: 'value', class: 'narrow'}],
    {fresh: () => freshEffect(node), title: 'effect'})];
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
    field('until (sensed)', attrSelect(node, 'until', sensedPredicateNames())),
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
export function select(key) {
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
  const shown = S.cy.$('.plan-current');
  if (shown.length) S.cy.animate({center: {eles: shown}, duration: 200});
}

function renderTabs() {
  const nav = document.getElementById('canvas-tabs');
  const tab = (id, label, cls = '') => h('button', {class: `${cls}${S.tab === id ? ' active' : ''}`, 'data-tab': id,
    onclick: () => { S.tab = id; S.selected = null; render(true); if (id.startsWith('event:')) showPanel('inspector'); }}, label);
  const sensed = S.live.view && S.live.view.event ? S.live.view.event.split(' ')[0] : null;
  nav.replaceChildren(tab('flow', 'Nominal flow'), ...events().map(e => tab(`event:${e.attrs.name}`, `⚡ ${e.attrs.name}`,
    `event-tab${sensed === e.attrs.name ? ' live-event' : ''}`)),
    tab('pddl', 'PDDL'));
}
export function renderPddl() {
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

export function render(fit = false) {
  const title = document.getElementById('title');
  title.textContent = title.title = `${S.tree.attrs.name || 'use case'} — ${S.file || 'new, not saved yet'}`;
  renderTabs();
  const pddl = S.tab === 'pddl';
  document.getElementById('cy-area').hidden = pddl;
  document.getElementById('pddl-view').hidden = !pddl;
  if (pddl) renderPddl(); else { S.cy.resize(); drawCanvas(fit); }
  renderInspector(); renderTypes(); renderPredicates(); renderFunctions(); renderProblems(); renderCatalogue();
  renderMessages(); renderPlan(); renderRun(); renderEventButtons(); renderGuide();
  const problem = document.getElementById('problem');
  const chosen = problem.value;
  problem.replaceChildren(...kids(child(S.tree, 'problems'), 'problem').map(p => h('option', {selected: p.attrs.name === chosen}, p.attrs.name)));
  document.getElementById('undo').disabled = !S.undo.length;
  document.getElementById('redo').disabled = !S.redo.length;
}
export function showPanel(id) {
  if (id === 'run-panel') refreshRuns();
  for (const b of document.querySelectorAll('#side-tabs button')) b.classList.toggle('active', b.dataset.panel === id);
  for (const p of document.querySelectorAll('#side .panel')) p.hidden = p.id !== id;
}
