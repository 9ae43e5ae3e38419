// The first-use walk-through (the Guide tab): the steps that build a small use case — a robot greets a
// child who may walk away — each one said in the page's own words, where to click, and ticked as soon as
// the model has what it asks for (read from the model, never from clicks: a step done another way, or
// undone, is seen so). A new, empty use case opens on it.

import {S} from './state.js';
import {actions, child, events, islands, kids, states, typeNames} from './tree.js';
import {h} from './forms.js';
import {snapshot} from './edits.js';

const predicates = kind => kids(child(S.tree, 'predicates'), 'predicate')
  .filter(p => (p.attrs.kind || 'internal') === kind && kids(p, 'param').length);
const effects = (node, tags) => node.children.filter(c => tags.includes(c.tag));

export const STEPS = [
  {title: 'The kinds of things',
   says: 'Types tab: "+ type" for each kind of thing the session has — a robot and a child.',
   done: () => typeNames().filter(Boolean).length >= 2},
  {title: 'The facts',
   says: 'Predicates tab: a sensed fact the robot\'s sensors report (child-here, with a child) and an internal ' +
         'one the robot keeps (greeted, with a robot and a child).',
   done: () => predicates('sensed').length >= 1 && predicates('internal').length >= 1},
  {title: 'The states',
   says: 'New state, once per moment of the session (waiting, child-arrived, child-greeted); select each and ' +
         'give it what holds there with "+ fact" (the arguments are variables, like ?c).',
   done: () => states().length >= 3 && states().filter(s => kids(s.node, 'fact').length).length >= 2},
  {title: 'The actions',
   says: 'New action, then click the state it leaves and the one it leads to; "+ add" says what it makes true ' +
         '(see-child adds child-here ?c, greet-child adds greeted ?r ?c).',
   done: () => actions().filter(a => effects(a.node, ['add', 'delete']).length).length >= 2},
  {title: 'A phase to go back to',
   says: 'Select the state a phase starts from (child-arrived), then New island: after an event the session ' +
         'goes back there. Put the phase\'s later states in it with their island field.',
   done: () => islands().some(i => kids(i.node, 'state').length >= 2)},
  {title: 'Something that may happen',
   says: 'New event: what the sensors may see at any time (the child leaves: add child-gone ?c) and, on its ' +
         'corrective action, what the robot does about it (call the child back).',
   done: () => events().some(e => effects(child(e, 'unexpected') || {children: []}, ['add']).length &&
                                 kids(e, 'corrective-action').some(c => effects(c, ['add', 'delete']).length))},
  {title: 'A session to run',
   says: 'Problems tab: "+ problem", its objects (nao a robot, ana a child) and a goal (greeted nao ana).',
   done: () => kids(child(S.tree, 'problems'), 'problem').some(p =>
     kids(child(p, 'objects'), 'object').length >= 1 && kids(child(p, 'goal'), 'fact').length >= 1)},
  {title: 'Checked and saved',
   says: 'Checks says "no errors" (a message takes you to its element); Save gives the use case its name. ' +
         'Plan shows the session step by step; the Run tab starts it.',
   done: () => !S.analysis.messages.some(m => m.severity === 'error') && S.file && snapshot() === S.saved},
];

// The steps, the first one not done marked as the one to do now.
export function renderGuide() {
  const box = document.getElementById('guide');
  if (!box) return;
  const done = STEPS.map(step => Boolean(step.done()));
  const now = done.indexOf(false);
  box.dataset.step = String(now < 0 ? STEPS.length : now);
  box.replaceChildren(
    h('h3', {}, 'First steps: a robot greets a child'),
    h('p', {class: 'hint'}, 'Each step is ticked when the use case has it, however it was made; Undo takes it back.'),
    h('ol', {class: 'guide-steps'}, ...STEPS.map((step, i) => h('li', {
      class: done[i] ? 'done' : i === now ? 'current' : 'later', 'data-step': String(i)},
      h('strong', {}, `${done[i] ? '✓ ' : ''}${step.title}`), h('div', {}, step.says)))),
    h('p', {class: now < 0 ? 'guide-end' : 'hint'},
      now < 0 ? 'Done: the use case is whole. Open a shipped one with New from template… to see more.' :
        `Now: step ${now + 1} of ${STEPS.length}.`));
}
