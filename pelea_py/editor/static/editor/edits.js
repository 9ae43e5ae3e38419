// Edits, undo and checks: every change to the tree goes through edit(), is kept for undo, redrawn and
// checked by the server (pelea check's checks); with the two ways the page talks: the server (api) and
// the status line (setStatus). The redraw itself lives in panels.js, which makes edits: main.js hands it
// over (drawWith), so that this module, which all the others use, imports none of them.

import {S} from './state.js';

// The page's whole redraw (render in panels.js), handed over once by main.js.
const page = {render: () => {}};
export function drawWith(render) { page.render = render; }
export function redraw() { page.render(); }

export const snapshot = () => JSON.stringify({tree: S.tree, catalogues: S.catalogues});
function restore(text) {
  const {tree, catalogues} = JSON.parse(text);
  S.tree = tree; S.catalogues = catalogues;
}
// Run an edit on the tree: kept for undo, redrawn, checked.
export function edit(change) {
  const before = snapshot();
  change();
  if (snapshot() === before) return;
  S.undo.push(before); S.redo = [];
  changed();
}
function changed() {
  redraw();
  scheduleCheck();
}
export function undo() { if (S.undo.length) { S.redo.push(snapshot()); restore(S.undo.pop()); changed(); } }
export function redo() { if (S.redo.length) { S.undo.push(snapshot()); restore(S.redo.pop()); changed(); } }

function scheduleCheck() {
  clearTimeout(S.check.timer);
  S.check.seq += 1;  // a check still in flight describes an older tree: its answer is dropped
  setStatus('checking…');
  S.check.timer = setTimeout(runCheck, 300);
}
async function runCheck() {
  const seq = ++S.check.seq;
  const answer = await api('/api/check', {tree: S.tree, catalogues: S.catalogues});
  if (seq !== S.check.seq || !answer) return;
  // a model that does not compile still shows the parameters it had when it last did
  if (!Object.keys(answer.parameters).length) answer.parameters = S.analysis.parameters;
  S.analysis = answer;
  redraw();
  summarize();
}
export function summarize() {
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
export const said = m => m.text.replace(/^[^:\s]+\.xml:\d+: /, '');
export function setStatus(text, error = false) {
  const status = document.getElementById('status');
  status.textContent = text;
  status.title = text;
  status.className = error ? 'error' : '';
}
export async function api(path, body) {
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
