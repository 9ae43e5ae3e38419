// The toolbar's commands: new state, action, island and event, insert a pattern, delete, save, plan, export.

import {S} from './state.js';
import {
  actions, allActionNames, child, el, events, findState, flow, islandKey, islands, kids, loops, moveInto,
  remove, section, states, uniqueName
} from './tree.js';
import {api, edit, setStatus, snapshot, summarize} from './edits.js';
import {nodeFor} from './placement.js';
import {h} from './forms.js';
import {render, select, showPanel} from './panels.js';

export function newState() {
  const taken = states().map(s => s.node.attrs.id);
  const id = uniqueName('state', taken);
  // Laid out by the engine, the new state goes where the engine puts it; drawn by hand, right of the
  // rightmost state, so that no two boxes overlap. Either way the view moves to it (see drawCanvas).
  const placed = S.cy.nodes('.state');
  const x = placed.length ? placed.boundingBox().x2 + 160 : 100;
  const y = placed.length ? (placed.boundingBox().y1 + placed.boundingBox().y2) / 2 : 100;
  edit(() => {
    const island = S.selected && S.selected.startsWith('island:') ? nodeFor(S.selected) : null;
    const node = el('state', S.byEngine ? {id} : {id, x: String(Math.round(x)), y: String(Math.round(y))});
    (island || section('workflow')).children.push(node);
    if (!section('workflow').attrs.start) section('workflow').attrs.start = id;
  });
  select(`state:${id}`);
}
export function connect(fromId, toId) {
  const name = uniqueName('action', allActionNames());
  edit(() => {
    const from = findState(fromId);  // an action goes where the state it leaves is (island, enabling group)
    from.parent.children.push(el('action', {name, from: fromId, to: toId}));
  });
  S.connectFrom = null;
  select(`action:${name}`);
}
// "+ action from here", then a click on empty canvas: the action and the state it leads to in one
// gesture. The new state is where the click was, in the island whose box the click is in (else in no
// island); the diagram as drawn (spread out, perhaps) becomes the layout, as when a box is dragged.
export function connectToNewState(fromId, position) {
  const id = uniqueName('state', states().map(s => s.node.attrs.id));
  const name = uniqueName('action', allActionNames());
  const inside = islands().find(({node}) => {
    const bb = S.cy.getElementById(`island:${islandKey(node)}`).boundingBox();
    return position.x > bb.x1 && position.x < bb.x2 && position.y > bb.y1 && position.y < bb.y2;
  });
  edit(() => {
    S.cy.nodes('.state').forEach(n => {
      const drawn = nodeFor(n.id());
      if (drawn) { drawn.attrs.x = String(Math.round(n.position('x'))); drawn.attrs.y = String(Math.round(n.position('y'))); }
    });
    findState(fromId).parent.children.push(el('action', {name, from: fromId, to: id}));
    const state = el('state', {id, x: String(Math.round(position.x)), y: String(Math.round(position.y))});
    (inside ? inside.node : section('workflow')).children.push(state);
  });
  S.connectFrom = null;
  select(`state:${id}`);
}
// Escape, or a click on empty canvas before the action's first state: no mode is left on, and the
// status line says the check again (the mode's message had replaced it).
export function cancelMode() {
  if (S.connectFrom === null) return false;
  S.connectFrom = null;
  summarize();
  return true;
}
export function newIsland() {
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
export function newEvent() {
  const name = uniqueName('event', events().map(e => e.attrs.name));
  const sensed = kids(child(S.tree, 'predicates'), 'predicate').find(p => p.attrs.kind === 'sensed');
  edit(() => {
    section('events').children.push(el('event', {name}, [
      el('unexpected', {}, [el('add', {predicate: sensed ? sensed.attrs.name : '', args: ''})]),
      el('corrective-action', {name: uniqueName('correction', allActionNames())})]));
  });
  select(`event:${name}`);
}
export function deleteSelected() {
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
// The file name asked in the page (a new use case's first save, or Save as): null when cancelled.
function askFileName() {
  const dialog = document.getElementById('save-dialog'), input = document.getElementById('save-name');
  document.getElementById('save-folder').textContent = S.folder || 'the editor\'s folder';
  input.value = S.file ? S.file.replace(/\.xml$/, '-copy.xml') : `${S.tree.attrs.name || 'use-case'}.xml`;
  return new Promise(resolve => {
    dialog.onclose = () => resolve(dialog.returnValue === 'save' ? input.value.trim() : null);
    dialog.returnValue = '';
    dialog.showModal();
    input.select();
  });
}
export async function save(asNew = false) {
  let fileName;
  if (!S.file || asNew === true) {
    fileName = await askFileName();
    if (!fileName) { setStatus('not saved: no file name given', true); return; }
  }
  const sent = snapshot();  // what is saved: an edit made while the answer comes stays unsaved
  let answer = await api('/api/save', {tree: S.tree, catalogues: S.catalogues, file_name: fileName,
    save_as: asNew === true});
  if (answer && answer.conflict) {
    if (!confirm(`${answer.error}\n\nOK: save anyway. Cancel: keep the file; reload the page to see it.`)) {
      setStatus(answer.error, true);
      return;
    }
    answer = await api('/api/save', {tree: JSON.parse(sent).tree, catalogues: S.catalogues, file_name: fileName,
      save_as: asNew === true, force: true});
  }
  if (!answer) return;
  S.file = answer.file; S.folder = answer.folder; S.analysis = answer.analysis; S.saved = sent;
  render();
  summarize();
  setStatus(`saved ${answer.saved.join(', ')} in ${answer.folder}` + (S.analysis.messages.some(m => m.severity === 'error') ? ' (with errors: see Checks)' : ''));
}
export async function plan() {
  const problem = document.getElementById('problem').value;
  setStatus('planning…');
  const answer = await api('/api/plan', {tree: S.tree, catalogues: S.catalogues, problem, target: 'numeric'});
  if (!answer) return;
  S.plan = answer; S.planStep = null;
  render();
  showPanel('plan-panel');
  setStatus(answer.solved ? `plan found: ${answer.steps.length} steps` : `no plan: ${answer.why || answer.status}`, !answer.solved);
}
export async function exportPddl() {
  const target = document.getElementById('pddl-target').value;
  const answer = await api('/api/export', {tree: S.tree, catalogues: S.catalogues, target});
  if (answer) document.getElementById('export-status').textContent = `written to ${answer.folder}: ${answer.written.join(', ')}`;
}
// New from template: a shipped use case opened as a new one, not saved yet (its first Save asks for a
// name); unsaved edits of the model open now are not lost without a word.
export async function fromTemplate() {
  const answer = await api('/api/templates');
  if (!answer) return;
  const dialog = document.getElementById('template-dialog'), select = document.getElementById('template-name');
  const described = Object.fromEntries(answer.templates.map(t => [t.name, t.description]));
  select.replaceChildren(...answer.templates.map(t => h('option', {value: t.name}, t.name)));
  const describe = () => { document.getElementById('template-description').textContent = described[select.value] || ''; };
  select.onchange = describe;
  describe();
  const chosen = await new Promise(resolve => {
    dialog.onclose = () => resolve(dialog.returnValue === 'start' ? select.value : null);
    dialog.returnValue = '';
    dialog.showModal();
  });
  if (!chosen) return;
  if (snapshot() !== S.saved && !confirm('The use case open now has unsaved changes. Start from the template anyway (they are lost)?')) return;
  const opened = await api('/api/template', {name: chosen});
  if (!opened) return;
  S.tree = opened.tree; S.catalogues = opened.catalogues || {}; S.analysis = opened.analysis; S.file = null;
  S.folder = opened.folder; S.undo = []; S.redo = []; S.selected = null; S.tab = 'flow'; S.drawnTab = null;
  S.saved = '';  // a new use case: unsaved until it has a name
  render(true);
  summarize();
  setStatus(`a new use case from the template ${chosen}: edit it, then Save to give it a name · unsaved changes`);
}
// Insert pattern: one idea the docs teach (a greeting phase, rounds, encourage until ready, an event with
// its correction, a group turn) put into the model at the selected state, its types the model's own as
// chosen here, with its catalogue lines; the server merges it (names already taken get a number), and
// it is one edit: Undo takes it all back.
export async function insertPattern() {
  const answer = await api('/api/patterns');
  if (!answer) return;
  const at = S.selected && S.selected.startsWith('state:') ? S.selected.slice(6) : null;
  const dialog = document.getElementById('pattern-dialog'), choice = document.getElementById('pattern-name');
  const byName = Object.fromEntries(answer.patterns.map(p => [p.name, p]));
  choice.replaceChildren(...answer.patterns.map(p => h('option', {value: p.name}, p.title)));
  const modelTypes = kids(child(S.tree, 'types'), 'type').map(t => t.attrs.name);
  const describe = () => {
    const chosen = byName[choice.value];
    document.getElementById('pattern-description').textContent = chosen.description;
    document.getElementById('pattern-where').textContent = !chosen.at_state ? 'It is added to the events.'
      : at ? `It starts from the selected state ${at}.` : 'Select the state it starts from first (an empty model needs none).';
    document.getElementById('pattern-types').replaceChildren(...chosen.types.map(kind => h('label', {class: 'row'},
      `its ${kind} is `, h('select', {'data-pattern-type': kind},
        ...[...new Set([...(modelTypes.includes(kind) ? [kind] : []), ...modelTypes])].map(t => h('option', {value: t}, `the model's ${t}`)),
        ...(modelTypes.includes(kind) ? [] : [h('option', {value: kind, selected: ''}, `a new type ${kind}`)])))));
  };
  choice.onchange = describe;
  describe();
  const chosen = await new Promise(resolve => {
    dialog.onclose = () => resolve(dialog.returnValue === 'insert' ? choice.value : null);
    dialog.returnValue = '';
    dialog.showModal();
  });
  if (!chosen) return;
  const types = Object.fromEntries([...document.querySelectorAll('#pattern-types select')].map(s => [s.dataset.patternType, s.value]));
  const merged = await api('/api/pattern', {name: chosen, at: byName[chosen].at_state ? at : null, types,
                                            tree: S.tree, catalogues: S.catalogues});
  if (!merged) return;
  S.done = merged.message;  // said by the check the edit starts (the status says "checking…" until then)
  edit(() => { S.tree = merged.tree; S.catalogues = merged.catalogues; });
  S.analysis = merged.analysis;
  if (merged.states.length) select(`state:${merged.states[0]}`);
}
