// The page's one mutable state: the model being edited (its tree and catalogues, as the server sent them
// and as edited since), what the server's last check said, what is selected and shown, the undo and redo
// stacks, the plan, a running or replayed session; and the diagram (cy, the cytoscape instance) and the
// pending timers. Every module reads and changes this one object; none keeps state of its own (edits.js
// only holds the redraw main.js hands it). main.js puts it on window as S, for the tests and the console.

export const S = {
  tree: null, catalogues: {}, analysis: {messages: [], parameters: {}, pddl: {}, problems: []},
  file: null, folder: null, selected: null, tab: 'flow', undo: [], redo: [], saved: '', connectFrom: null,
  done: '',  // what the last edit did besides, said once in the status line
  plan: null, planStep: null,
  live: {records: [], session: null, view: null, replay: null, socket: null},
  ghosts: new WeakMap(),  // a section not in the model, drawn empty: where it joins the tree (tree.js)
  cy: null,  // the diagram, made at start (main.js)
  check: {timer: null, seq: 0},  // the server's check of the tree, due after the last edit
  timelineTimer: null,  // the session's timeline strip, fetched again after the last record
};
