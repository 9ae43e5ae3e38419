// The use-case editor: the model is the XML tree the server sends ({tag, attrs, text, children});
// every edit changes that tree, is kept for undo, and is checked by the server (pelea check's checks).
// This is its entry (index.html loads it as a module, after the vendored cytoscape and the layout engine's scripts):
// it makes the diagram, wires the toolbar, the panels' buttons and the keys to their handlers, loads
// the model from the server, and says the page is ready (document.body.dataset.ready).

import {S} from './state.js';
import {api, drawWith, edit, redo, setStatus, snapshot, summarize, undo} from './edits.js';
import {nodeFor} from './placement.js';
import {states} from './tree.js';
import {refreshRuns, replayLoad, replayMove, runAttach, runStart, runStop} from './session.js';
import {dropped, fitView, READABLE_ZOOM, runLayout, showViewHint, STYLE} from './diagram.js';
import {render, renderPddl, select, showPanel} from './panels.js';
import {cancelMode, connect, connectToNewState, deleteSelected, exportPddl, fromTemplate, insertPattern, newEvent, newIsland, newState, plan,
  save} from './toolbar.js';

// The page's introspection surface, for the browser tests (driver.execute_script) and the console: a
// module makes no globals, so what they read is put on window here, and only that.
window.S = S;
Object.defineProperty(window, 'cy', {get: () => S.cy});
window.READABLE_ZOOM = READABLE_ZOOM;
window.setStatus = setStatus;

drawWith(render);  // an edit, undo or check redraws the page

async function start() {
  S.cy = cytoscape({container: document.getElementById('cy'), style: STYLE, maxZoom: 2.5, minZoom: 0.1, boxSelectionEnabled: false});
  S.cy.on('viewport add remove position', showViewHint);
  S.cy.on('tap', 'node, edge', e => {
    const id = e.target.id();
    if (S.connectFrom !== null && id.startsWith('state:')) {
      if (S.connectFrom === '') { S.connectFrom = id.slice(6); setStatus(`new action from ${S.connectFrom}: click the state it leads to`); return; }
      connect(S.connectFrom, id.slice(6));
      return;
    }
    if (/^(state|action|island|event|corrective):/.test(id)) select(id);
  });
  S.cy.on('tap', e => {
    if (e.target !== S.cy) return;
    if (S.connectFrom) { connectToNewState(S.connectFrom, e.position); return; }  // from a state: a new one here
    cancelMode();
    S.selected = null;
    render();
  });
  S.cy.on('dragfree', 'node.state', e => dropped(e.target));
  S.cy.on('dragfree', 'node.corrective', e => edit(() => {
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
  document.getElementById('layout').onclick = runLayout;
  document.getElementById('save').onclick = () => save();
  document.getElementById('from-template').onclick = fromTemplate;
  document.getElementById('insert-pattern').onclick = insertPattern;
  document.getElementById('save-as').onclick = () => save(true);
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
    if (e.key === 'Escape') cancelMode();
  });
  window.addEventListener('beforeunload', e => { if (snapshot() !== S.saved) e.preventDefault(); });
  const answer = await api('/api/model');
  if (!answer) return;
  S.tree = answer.tree; S.catalogues = answer.catalogues || {}; S.analysis = answer.analysis; S.file = answer.file;
  S.folder = answer.folder;
  S.saved = snapshot();
  render(true);
  summarize();
  if (!states().length) showPanel('guide');  // a new, empty use case starts with the walk-through
  await refreshRuns();
  document.body.dataset.ready = 'true';
}
start();
