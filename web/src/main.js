// The playground: an editor holding a CBT document (JSON or BehaviorTree.CPP XML), the tree
// drawn, its initial requirements R (formula and DNF), the witness of a cube highlighted step by
// step, a state panel checked against R, the diagnostics as markers, and problems shown where
// they point. Every request goes to the cbtreq that serves this page.
import { EditorView, basicSetup } from 'codemirror';
import { Compartment } from '@codemirror/state';
import { keymap } from '@codemirror/view';
import { json } from '@codemirror/lang-json';
import { xml } from '@codemirror/lang-xml';
import { setDiagnostics } from '@codemirror/lint';
import './app.css';
import { post, isXml } from './api.js';
import { problemMarks, jsonValueRanges, placeText } from './locate.js';
import { TreeView } from './tree.js';
import { EXAMPLES } from './examples.js';
import { shareLink, documentOfLink } from './share.js';
import { formatted } from './format.js';

const $ = (id) => document.getElementById(id);
const h = (tag, attrs = {}, ...children) => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else if (v !== undefined && v !== null && v !== false) e.setAttribute(k, v);
  }
  for (const c of children.flat()) if (c !== null && c !== undefined) e.append(c);
  return e;
};

const tree = new TreeView($('tree'), $('tree-info'), (node) => showInEditor(node));
const page = {
  conditions: [],
  answer: null,      // the last /requirements answer
  semantics: 'plans',
  findings: new Map(),  // pointer -> marks of the diagnostics
  witness: null,     // {cube, index, step}
  check: null,       // the last /check answer
  state: new Map(),  // condition -> true | false (a free condition is absent)
  focus: 'none',     // what the tree shows besides the findings: 'cube' or 'state'
  serial: 0,
  found: null,       // the node the find box shows: {pointer, index}
  difference: null,  // compare: the cube picked, {key, k, cube, plans, execution} (the two checks)
};

// ---- the editor --------------------------------------------------------------------------
const language = new Compartment();
let timer = null;
const editor = new EditorView({
  parent: $('editor'),
  extensions: [
    basicSetup,
    language.of(json()),
    keymap.of([{ key: 'Mod-Enter', run: () => { solve(); return true; } }]),
    EditorView.updateListener.of((u) => {
      if (!u.docChanged) return;
      markEdited();
      clearTimeout(timer);
      timer = setTimeout(solve, 700);
    }),
  ],
});

function text() {
  return editor.state.doc.toString();
}

function load(content) {
  editor.dispatch({
    changes: { from: 0, to: editor.state.doc.length, insert: content },
    effects: language.reconfigure(isXml(content) ? xml() : json()),
  });
  page.state = initialState(content);
  clearTimeout(timer);
  solve();
}

// The state panel's start: the document's initial_state (JSON), else nothing fixed.
function initialState(content) {
  if (isXml(content)) return new Map();
  try {
    const given = JSON.parse(content).initial_state;
    return new Map(given && typeof given === 'object' ? Object.entries(given).filter(([, v]) => typeof v === 'boolean') : []);
  } catch {
    return new Map();
  }
}

// The example menu says "(edited)" once the document differs from the example it shows.
function markEdited() {
  const menu = $('examples');
  EXAMPLES.forEach((e, k) => {
    const edited = k === Number(menu.value) && text() !== e.text;
    menu.options[k].textContent = e.name + (edited ? ' (edited)' : '');
  });
}

// ---- requests ------------------------------------------------------------------------------
function status(message, kind = '') {
  $('status').textContent = message;
  $('status').className = kind;
}

function chosenSemantics() {
  return $('semantics').value || undefined;
}

// The options of the header's menus, as query parameters (empty: as the document says).
function chosenOptions() {
  return {
    semantics: chosenSemantics(),
    outcomes: $('outcomes').value || undefined,
    max_failures: $('max-failures').value || undefined,
  };
}

async function solve() {
  const serial = ++page.serial;
  const doc = text();
  editor.dispatch({ effects: language.reconfigure(isXml(doc) ? xml() : json()) });
  status('solving…', 'busy');
  try {
    const v = await post('/validate', doc, chosenOptions());
    if (serial !== page.serial) return;
    greyRefusedSemantics(doc, serial).catch(() => {});
    if (!v.ok) return showRefused(v.json, doc, serial);
    clearProblem();
    showWarnings(v.json.warnings || [], doc);
    page.semantics = v.json.semantics;
    page.outcomes = v.json.outcomes;
    page.conditions = v.json.conditions;
    tree.show(v.json.tree);
    if ($('find').value.trim()) find(false);
    if (page.answer) {
      page.answer = null;
      $('answer').replaceChildren(document.createTextNode('solving…'));
      $('witness').hidden = true;
    }
    const explain = page.semantics !== 'compare';
    const profile = explain && page.outcomes !== 'nominal';  // how many failures the tree survives
    const r = await post('/requirements', doc, {
      ...chosenOptions(), explain: explain || undefined, diagnose: explain || undefined,
      failure_profile: profile || undefined,
    });
    if (serial !== page.serial) return;
    if (!r.ok) return showProblem(r.json, doc, { keepTree: true });  // valid, but not solved (a limit, the time budget)
    page.answer = r.json;
    page.witness = null;
    page.focus = 'none';
    renderAnswer();
    renderFindings();
    renderStatePanel();
    const parting = r.json.semantics === 'compare' && ['only_plans', 'only_execution'].find((k) => r.json[k].dnf.length);
    if (parting) await pickDifference(parting, 0);  // where the two part, on the tree from the start
    status(`solved in ${r.json.stats.time_ms} ms`, 'ok');
    if (page.state.size) await runCheck();
    else repaint();
  } catch (e) {
    if (serial === page.serial) status(`no answer from cbtreq: ${e.message}`, 'error');
  }
}

// A document the chosen semantics refuses (a decorator under plans): its tree still drawn
// (as the execution semantics, which takes every node, reads it), the refusing nodes marked.
async function showRefused(problem, doc, serial) {
  const refusal = problem.status === 422 && (problem.errors || []).some((e) => /semantics/.test(e.detail || ''));
  const drawn = refusal && chosenSemantics() !== 'execution' ? await post('/validate', doc, { ...chosenOptions(), semantics: 'execution' }) : null;
  if (serial !== page.serial) return;
  if (!drawn || !drawn.ok) return showProblem(problem, doc);
  tree.show(drawn.json.tree);
  showProblem(problem, doc, { keepTree: true });
  const marks = new Map();
  for (const e of problem.errors) {
    if (e.pointer && e.pointer.startsWith('/tree')) marks.set(e.pointer, { classes: ['failing'], badge: '✗', note: e.detail });
  }
  tree.setMarks(marks);
}

// The semantics menu greys out what the document cannot take, the reason as the tooltip.
async function greyRefusedSemantics(doc, serial) {
  const v = await post('/validate', doc, { semantics: 'plans' });
  if (serial !== page.serial) return;
  const refused = !v.ok && v.json.status === 422 && (v.json.errors || []).some((e) => /semantics/.test(e.detail || ''));
  for (const option of $('semantics').options) {
    if (option.value !== 'plans' && option.value !== 'compare') continue;
    option.disabled = refused && $('semantics').value !== option.value;
    option.title = refused ? `the plans semantics refuses this document: ${v.json.errors[0].detail}` : '';
  }
}

async function runCheck() {
  const state = Object.fromEntries(page.state);
  page.check = null;
  if (!page.state.size) {
    renderVerdict();
    repaint();
    return;
  }
  if (page.semantics === 'compare') {
    renderVerdict('a state is checked under plans or execution: choose one of them');
    return;
  }
  const serial = page.serial;
  const r = await post('/check', text(), chosenOptions(), state);
  if (serial !== page.serial) return;
  if (!r.ok) {
    renderVerdict(`${r.json.title}: ${r.json.detail}`);
    return;
  }
  page.check = r.json.check;
  page.focus = 'state';
  $('witness').hidden = true;
  document.querySelectorAll('table.dnf tr.selected').forEach((row) => row.classList.remove('selected'));
  renderVerdict();
  repaint();
}

// ---- problems ------------------------------------------------------------------------------
function clearProblem() {
  $('problem').hidden = true;
  $('problem').replaceChildren();
  editor.dispatch(setDiagnostics(editor.state, []));
}

// The answers of the document before it are gone with it: nothing stale stays on the page.
function clearAnswer(keepTree) {
  page.answer = null;
  page.check = null;
  page.witness = null;
  page.findings = new Map();
  page.focus = 'none';
  if (keepTree) tree.setMarks(new Map());
  else tree.clear();
  $('answer').replaceChildren();
  $('witness').hidden = true;
  $('diagnostics').replaceChildren();
  $('state').replaceChildren();
}

// The document's warnings (a condition used but not declared, ...) marked in the editor, as
// the linter's are: the answer is given, but may not be the one meant.
function showWarnings(warnings, doc) {
  const marks = problemMarks(doc, { title: 'Warning', errors: warnings });
  editor.dispatch(setDiagnostics(editor.state, marks.map((m) => ({
    from: m.range[0], to: m.range[1], severity: 'warning', message: m.message,
  }))));
}

function showProblem(problem, doc, { keepTree = false } = {}) {
  status(problem.title || 'error', 'error');
  clearAnswer(keepTree);
  const marks = problemMarks(doc, problem);
  const list = h('ul', {}, (problem.errors || []).map((e, k) =>
    h('li', {},
      h('a', { href: '#', class: 'pointer', onclick: (ev) => { ev.preventDefault(); goTo(marks[k]); } },
        e.line ? placeText(e) : e.pointer || '(document)'),
      ' ', e.detail)));
  $('problem').replaceChildren(
    h('h2', {}, `${problem.status || ''} ${problem.title || 'Error'}`),
    h('p', { class: 'detail' }, problem.detail || ''),
    list);
  $('problem').hidden = false;
  editor.dispatch(setDiagnostics(editor.state, marks.map((m) => ({
    from: m.range[0], to: m.range[1], severity: 'error', message: m.message,
  }))));
  if (marks.length) goTo(marks[0]);
}

function goTo(mark) {
  editor.dispatch({ selection: { anchor: mark.range[0] }, scrollIntoView: true });
}

// A node clicked on the tree: its place in the document selected (its XML element's line, or
// the JSON value its pointer names).
function showInEditor(node) {
  const doc = text();
  let range = null;
  if (isXml(doc) && node.line && !node.file) {
    const line = editor.state.doc.line(Math.min(node.line, editor.state.doc.lines));
    range = [line.from, line.to];
  } else if (!isXml(doc)) {
    range = jsonValueRanges(doc).get(node.pointer) || null;
  }
  if (!range) return;
  editor.dispatch({ selection: { anchor: range[0], head: range[1] }, scrollIntoView: true });
  editor.focus();
}

// ---- the answer ----------------------------------------------------------------------------
function dnfTable(dnf, conditions, onPick, empty = 'no cube: R is false') {
  // past 8 conditions a column each is too wide to read: the cubes as literals
  const wide = conditions.length > 8;
  const head = h('tr', {}, h('th', {}, '#'), wide ? h('th', {}, 'cube') : conditions.map((c) => h('th', {}, c)));
  const rows = dnf.map((cube, k) => {
    if (wide) {
      return h('tr', { 'data-cube': k, class: onPick ? 'pick' : '', onclick: onPick ? () => onPick(k) : undefined },
        h('td', {}, String(k + 1)), h('td', { class: 'cube' }, cube.join(' & ') || 'true'));
    }
    const value = new Map(cube.map((l) => (l.startsWith('!') ? [l.slice(1), false] : [l, true])));
    return h('tr', { 'data-cube': k, class: onPick ? 'pick' : '', onclick: onPick ? () => onPick(k) : undefined,
                     title: onPick ? 'show the witness of this cube on the tree' : undefined },
      h('td', {}, String(k + 1)),
      conditions.map((c) => {
        const v = value.get(c);
        return h('td', { class: v === undefined ? 'free' : v ? 'true' : 'false' }, v === undefined ? '–' : v ? 'true' : 'false');
      }));
  });
  if (!dnf.length) rows.push(h('tr', {}, h('td', { colspan: wide ? 2 : conditions.length + 1 }, empty)));
  return h('table', { class: 'dnf' }, h('thead', {}, head), h('tbody', {}, rows));
}

function requirementsBlock(title, req, conditions, onPick) {
  return h('div', { class: 'requirements' },
    h('h3', {}, title),
    h('p', {}, 'R = ', h('code', { class: 'formula' }, req.formula)),
    req.satisfiable === undefined ? null
      : h('p', { class: 'facts' }, req.valid ? 'valid: every initial state works' : req.satisfiable ? 'satisfiable, not valid' : 'unsatisfiable: no initial state works'),
    req.circuit
      ? h('p', { class: 'facts' }, `R's DNF needs more cubes than max_cubes: the answer is its circuit, `
        + `${req.circuit.nodes.length} nodes (requirements.circuit in the JSON; state checks work on it)`)
      : dnfTable(req.dnf, conditions, onPick));
}

function renderAnswer() {
  const a = page.answer;
  const conditions = a.conditions || page.conditions;
  const out = [];
  if (a.semantics === 'compare') {
    out.push(requirementsBlock('plans', a.plans, conditions));
    out.push(requirementsBlock('execution', a.execution, conditions));
    for (const [key, what] of [['only_plans', 'States where a plan succeeds but the tick fails'],
                                ['only_execution', 'States where the tick succeeds but no plan does']]) {
      const d = a[key];
      out.push(h('div', { class: 'difference', id: key },
        h('h3', {}, what, ' ', h('span', { class: 'key' }, `(${key})`)),
        h('p', {}, h('code', { class: 'formula' }, d.formula)),
        d.example ? h('p', { class: 'facts' }, 'for example ', h('code', {}, stateWords(d.example))) : null,
        dnfTable(d.dnf, conditions, (k) => pickDifference(key, k), 'none: the two agree here'),
        d.dnf.length ? h('p', { class: 'facts' }, 'click a row to see the plan and the run from it') : null));
    }
  } else {
    const k = a.max_failures;
    const under = !a.outcomes ? ''
      : `, ${a.outcomes}, ${k === 'unbounded' ? 'any number of failures' : `at most ${k} failure${k === 1 ? '' : 's'}`}`;
    const block = requirementsBlock(`initial requirements (${a.semantics}${under})`, a.requirements, conditions,
      a.witnesses ? (k) => pickCube(k) : null);
    if (a.witnesses && a.requirements.dnf && a.requirements.dnf.length) {
      block.append(h('p', { class: 'facts', id: 'pick-hint' },
        `click a row to see its ${a.semantics === 'plans' ? 'plan' : 'run'} on the tree (◀ ▶ or ← → to step)`));
    }
    out.push(block);
    if (a.fragile) {
      const block = requirementsBlock('fragile: nominal R that a failure can break', a.fragile, conditions,
        (k) => pickCube(k, 'fragile'));
      block.id = 'fragile';
      block.append(h('p', { class: 'facts' }, `${a.fragile.schedules.length} failure schedule(s) in the answer` +
        (a.fragile.schedules_left_out ? `, ${a.fragile.schedules_left_out} left out` : '') +
        ': click a row to see its schedule on the tree'));
      out.push(block);
    }
    if (a.k_profile) out.push(profileBlock(a.k_profile));
  }
  out.push(h('details', { class: 'stats' }, h('summary', {}, 'stats'),
    h('pre', {}, JSON.stringify({ horizon: a.horizon, engine: a.engine, stats: a.stats }, null, 1))));
  $('answer').replaceChildren(...out);
  $('witness').hidden = true;
}

// How many allowed states robust R keeps for each number of failures, as rows with a bar.
function profileBlock(p) {
  const row = (label, step) => h('tr', {},
    h('td', {}, label), h('td', {}, String(step.states)),
    h('td', {}, `${(100 * step.fraction).toFixed(1)}%`),
    h('td', { class: 'bar' }, h('span', { style: `width: ${(100 * step.fraction).toFixed(1)}%` })));
  const rows = p.steps.map((st) => row(`at most ${st.max_failures}`, st));
  if (!p.settled) rows.push(row('unbounded', p.unbounded));
  return h('div', { class: 'profile', id: 'k-profile' },
    h('h3', {}, 'failures survived: robust R by max_failures'),
    h('table', { class: 'dnf' },
      h('thead', {}, h('tr', {}, ['failures', 'states', 'of allowed', ''].map((t) => h('th', {}, t)))),
      h('tbody', {}, rows)),
    h('p', { class: 'facts' }, p.settled ? `from ${p.steps.length - 1} failures on, as for any number`
      : 'still shrinking after 8 failures; the last row is any number'));
}

function renderFindings() {
  page.findings = new Map();
  const list = page.answer.diagnostics || [];
  for (const f of list) {
    if (!f.pointer.startsWith('/tree')) continue;
    const m = page.findings.get(f.pointer) || { classes: ['finding'], badge: '⚠', note: '' };
    m.note += (m.note ? '\n' : '') + `${f.code}: ${f.reason}`;
    page.findings.set(f.pointer, m);
  }
  // a finding clicked: its node shown on the tree and its place selected in the document
  const pick = (f) => {
    if (f.pointer.startsWith('/tree')) tree.reveal(f.pointer);
    showInEditor(f);
  };
  const item = (f, text) => h('li', { 'data-code': f.code, class: 'pick', title: 'show it', onclick: () => pick(f) },
    h('span', { class: 'code' }, f.code), ' ', h('span', { class: 'pointer' }, f.line ? placeText(f) : f.pointer),
    ' ', text);
  const warnings = page.answer.warnings || [];
  $('diagnostics').replaceChildren(
    warnings.length ? h('h3', {}, `warnings (${warnings.length})`) : '',
    h('ul', { id: 'warnings' }, warnings.map((w) => item(w, w.detail))),
    page.answer.diagnostics === undefined ? '' : h('h3', {}, list.length ? `diagnostics (${list.length})` : 'diagnostics: none'),
    h('ul', {}, list.map((f) => item(f, f.reason))));
}

// ---- witnesses -----------------------------------------------------------------------------
function stepsOf(w) {
  if (w.plan) return w.plan.map((s) => s.nodes);
  return w.trace.map((t) => [t]);
}

// The runs a picked row shows: a cube's witnesses, or a fragile cube's failure schedule.
function runsOf(wk) {
  if (wk.source === 'fragile') return [page.answer.fragile.schedules[wk.cube]].filter(Boolean);
  return (page.answer.witnesses || [])[wk.cube] || [];
}

function pickCube(k, source = 'cube') {
  page.witness = { cube: k, index: 0, step: 0, source };
  page.focus = 'cube';
  renderWitness();
  repaint();
}

function describe(node) {
  const what = node.action || node.condition || node.name || node.type;
  const status = node.status ? ` → ${node.status}` : '';
  const lit = node.false_literal ? ` (${node.false_literal} is false)` : '';
  const retry = node.retry ? ` [retry ${node.retry}]` : '';
  const chosen = node.failed_by_outcome ? ' ⚡ fails by its outcome' : '';
  return `${node.type} ${what}${status}${lit}${chosen}${retry}`;
}

function renderWitness() {
  const box = $('witness');
  const wk = page.witness;
  const all = runsOf(wk);
  document.querySelectorAll('#answer .requirements').forEach((block) => {
    const mine = (block.id === 'fragile') === (wk.source === 'fragile');
    block.querySelectorAll('tr.pick').forEach((r) => r.classList.toggle('selected', mine && Number(r.dataset.cube) === wk.cube));
  });
  if (!all.length) {
    box.replaceChildren(h('p', {}, wk.source === 'fragile' ? 'no schedule was given for this cube (max_witnesses)'
      : 'no witness was given for this cube (max_witnesses)'));
    box.hidden = false;
    return;
  }
  const w = all[wk.index];
  const steps = stepsOf(w);
  const move = (d) => { wk.step = Math.min(Math.max(wk.step + d, 0), steps.length - 1); renderWitness(); repaint(); };
  const other = (d) => { wk.index = (wk.index + d + all.length) % all.length; wk.step = 0; renderWitness(); repaint(); };
  const title = wk.source === 'fragile'
    ? `fragile cube ${wk.cube + 1}: the failure schedule that breaks it (${(w.failures || []).length} failure(s))`
    : `cube ${wk.cube + 1}: ${w.plan ? 'plan' : 'run'} ${wk.index + 1} of ${all.length}`;
  box.replaceChildren(
    h('h3', {}, title),
    h('p', {}, 'from the states ', h('code', {}, w.states.join(' & ') || 'any'), w.result ? `, the tick returns ${w.result}` : ''),
    h('div', { class: 'stepper' },
      h('button', { type: 'button', id: 'step-prev', onclick: () => move(-1) }, '◀'),
      h('span', { id: 'step-label' }, `step ${wk.step + 1} of ${steps.length}`),
      h('button', { type: 'button', id: 'step-next', onclick: () => move(1) }, '▶'),
      all.length > 1 ? h('button', { type: 'button', onclick: () => other(1) }, `next ${w.plan ? 'plan' : 'run'}`) : null),
    h('ol', { class: 'steps' }, steps.map((nodes, k) =>
      h('li', { class: k === wk.step ? 'current' : '' }, nodes.map(describe).join(', ')))));
  box.hidden = false;
  for (const n of steps[wk.step]) tree.reveal(n.pointer);
}

// ---- the state panel -----------------------------------------------------------------------
function renderStatePanel() {
  for (const c of [...page.state.keys()]) if (!page.conditions.includes(c)) page.state.delete(c);
  const rows = page.conditions.map((c) => {
    const v = page.state.has(c) ? String(page.state.get(c)) : 'free';
    return h('div', { class: 'toggle3', 'data-condition': c },
      h('span', { class: 'name' }, c),
      ['true', 'false', 'free'].map((value) => h('button', {
        type: 'button', 'data-value': value, class: v === value ? 'on' : '', 'aria-pressed': String(v === value),
        onclick: () => {
          if (value === 'free') page.state.delete(c);
          else page.state.set(c, value === 'true');
          renderStatePanel();
          runCheck();
        },
      }, value)));
  });
  $('state').replaceChildren(h('h3', {}, 'check a state'), h('div', { class: 'conditions' }, rows), h('p', { id: 'verdict' }));
  renderVerdict();
}

function renderVerdict(message) {
  const v = $('verdict');
  if (!v) return;
  v.className = '';
  if (message) {
    v.textContent = message;
    return;
  }
  if (!page.state.size) {
    v.textContent = 'set some conditions to check a state';
    return;
  }
  if (!page.check) {
    v.textContent = 'checking…';
    return;
  }
  const c = page.check;
  v.className = c.holds ? 'holds' : 'fails';
  const parts = [h('strong', {}, c.holds ? 'holds' : 'fails'),
    c.holds ? ': every allowed state that agrees with it is in R' : ': a state that agrees with it is outside R'];
  if (c.counterexample) parts.push(h('br'), 'counterexample: ', h('code', {}, stateWords(c.counterexample)));
  if (c.why && c.why.length) {
    parts.push(h('ul', { class: 'why' }, c.why.map((w) => h('li', {
      style: `margin-left: ${w.depth * 1.2}em`, 'data-pointer': w.pointer,
      onclick: () => showInEditor(w), title: 'show it in the document',
    }, w.text))));
  }
  if (c.nearest_fixes && c.nearest_fixes.length) {
    parts.push(h('div', { class: 'fixes' }, 'to succeed: ', c.nearest_fixes.map((f) => h('button', {
      type: 'button', class: 'fix', title: 'check ' + stateWords(f.state),
      onclick: () => {
        page.state = new Map(Object.entries(f.state));
        renderStatePanel();
        runCheck();
      },
    }, f.changes.map(changeWords).join(' and '))), c.more_fixes ? ' …' : ''));
  } else if (c.nearest_fixes) {
    parts.push(h('br'), 'no change of conditions makes it succeed: R has no allowed state');
  }
  v.replaceChildren(...parts);
}

// A fix's change in words: a condition the state fixes is flipped, a free one set.
function changeWords(literal) {
  const name = literal.replace(/^!/, '');
  const value = !literal.startsWith('!');
  return page.state.has(name) ? `flip ${name}` : `set ${name} ${value}`;
}

function stateWords(state) {
  return Object.entries(state).map(([k, b]) => (b ? k : '!' + k)).join(' & ');
}

// ---- what the tree shows -------------------------------------------------------------------
function addMark(marks, pointer, cls, badge, note) {
  const m = marks.get(pointer) || { classes: [], badge: '', note: '' };
  if (cls) m.classes.push(cls);
  if (badge) { m.badge = badge; m.note = note || ''; }
  marks.set(pointer, m);
}

function traceMarks(marks, trace) {
  for (const t of trace) addMark(marks, t.pointer, 'in-witness');
  for (const t of trace) addMark(marks, t.pointer, t.status);
}

function repaint() {
  const marks = new Map();
  for (const [p, f] of page.findings) marks.set(p, { classes: [...f.classes], badge: f.badge, note: f.note });
  if (page.found) addMark(marks, page.found.pointer, 'found');
  if (page.focus === 'cube' && page.witness) {
    const w = runsOf(page.witness)[page.witness.index];
    if (w) {
      const steps = stepsOf(w);
      steps.flat().forEach((n) => addMark(marks, n.pointer, 'in-witness'));
      if (w.trace) w.trace.forEach((t) => addMark(marks, t.pointer, t.status));
      // the failures chosen so far: those of the steps up to the current one
      steps.slice(0, page.witness.step + 1).flat().filter((n) => n.failed_by_outcome)
        .forEach((n) => addMark(marks, n.pointer, 'failing', '⚡✗', 'fails by its outcome here'));
      steps[page.witness.step].forEach((n) => addMark(marks, n.pointer, 'current'));
    }
  } else if (page.focus === 'difference' && page.difference) {
    const d = page.difference;
    const plan = d.plans.plans && d.plans.plans[0];
    if (plan) plan.plan.flatMap((st) => st.nodes || []).forEach((n) => addMark(marks, n.pointer, 'in-witness'));
    const run = d.key === 'only_plans' ? d.execution.run : d.execution.runs && d.execution.runs[0];
    if (run) for (const t of run.trace) addMark(marks, t.pointer, t.status);
    for (const p of partingNodes(d)) addMark(marks, p, 'failing', '≠', 'here the two semantics part');
  } else if (page.focus === 'state' && page.check) {
    const c = page.check;
    if (c.holds) {
      if (c.runs && c.runs[0]) traceMarks(marks, c.runs[0].trace);
      if (c.plans && c.plans[0]) c.plans[0].plan.flatMap((st) => st.nodes || []).forEach((n) => addMark(marks, n.pointer, 'in-witness'));
    } else {
      if (c.run) {
        traceMarks(marks, c.run.trace);
        const failed = c.run.trace.filter((t) => t.status === 'failure' && t.false_literal);
        const last = failed[failed.length - 1];
        if (last) addMark(marks, last.pointer, 'failing', `✗ ${last.false_literal}`, `fails: ${last.false_literal} is false`);
        if (c.run.false_goal) addMark(marks, '/tree', 'failing', `goal ✗ ${c.run.false_goal}`, 'the goal literal is false at the end');
      }
      for (const a of c.alternatives || []) {
        if (a.fails_at) addMark(marks, a.fails_at.pointer, 'failing', `✗ ${a.fails_at.false_literal}`, `fails at step ${a.fails_at.step}: ${a.fails_at.false_literal} is false`);
        if (a.false_goal) addMark(marks, a.pointer, 'failing', `goal ✗ ${a.false_goal}`, 'the goal literal is false at the end');
      }
    }
  }
  tree.setMarks(marks);
}

// ---- compare -------------------------------------------------------------------------------
// A cube of only_plans or only_execution: the check of its states under both semantics, the
// plan and the run lit on the tree, and where they part marked ≠.
async function pickDifference(key, k) {
  const cube = page.answer[key].dnf[k];
  const state = Object.fromEntries(cube.map((l) => (l.startsWith('!') ? [l.slice(1), false] : [l, true])));
  const serial = page.serial;
  const [plans, execution] = await Promise.all(['plans', 'execution'].map((semantics) =>
    post('/check', text(), { ...chosenOptions(), semantics }, state)));
  if (serial !== page.serial) return;
  if (!plans.ok || !execution.ok) return status(`cannot check the cube: ${(plans.ok ? execution : plans).json.detail}`, 'error');
  page.difference = { key, k, cube, plans: plans.json.check, execution: execution.json.check };
  page.focus = 'difference';
  document.querySelectorAll('.difference tr.pick').forEach((r) =>
    r.classList.toggle('selected', r.closest('.difference').id === key && Number(r.dataset.cube) === k));
  renderDifference();
  repaint();
}

// Where the two semantics part, for the cube picked: the nodes that make the failing side fail.
// (the execution run's deepest reasons, or the leaf where each alternative's plans fail).
function partingNodes(d) {
  if (d.key === 'only_execution') return (d.plans.alternatives || []).map((a) => a.fails_at?.pointer || a.pointer);
  const why = d.execution.why || [];
  return why.filter((w, i) => !(why[i + 1] && why[i + 1].depth > w.depth)).map((w) => w.pointer);
}

function renderDifference() {
  const d = page.difference;
  const plan = d.plans.plans && d.plans.plans[0];
  const run = d.key === 'only_plans' ? d.execution.run : d.execution.runs && d.execution.runs[0];
  const box = $('witness');
  box.replaceChildren(
    h('h3', {}, `${d.key === 'only_plans' ? 'a plan succeeds, the tick fails' : 'the tick succeeds, no plan does'}: cube ${d.k + 1}`),
    h('p', {}, 'from ', h('code', {}, d.cube.join(' & ') || 'any state')),
    plan ? h('p', {}, 'the plan (blue): ', plan.plan.map((st) => (st.nodes || []).map((n) => n.action || n.condition).join(' ')).filter(Boolean).join(' → ')) : null,
    run ? h('p', {}, `the run (green and red) returns ${run.result}`) : null,
    h('p', {}, 'why the other side fails (≠ on the tree):'),
    h('ul', { class: 'why' }, ((d.key === 'only_plans' ? d.execution : d.plans).why || []).map((w) =>
      h('li', { style: `margin-left: ${w.depth * 1.2}em` }, w.text))));
  box.hidden = false;
}

// ---- find ----------------------------------------------------------------------------------
// The drawn tree's nodes in pre-order.
function treeNodes() {
  const out = [];
  const stack = tree.data ? [tree.data] : [];
  while (stack.length) {
    const n = stack.pop();
    out.push(n);
    for (const c of [...(n.children || [])].reverse()) stack.push(c);
  }
  return out;
}

// The nodes a query names: a number is a line of the document (an XML element's, or the
// deepest JSON node whose value spans it); else a part of a name, action or condition ID, type
// or pointer.
function matches(query) {
  const q = query.trim().toLowerCase();
  if (!q) return [];
  const nodes = treeNodes();
  if (/^\d+$/.test(q)) {
    const line = Number(q);
    if (isXml(text())) return nodes.filter((n) => n.line === line && !n.file);
    const ranges = jsonValueRanges(text());
    const doc = editor.state.doc;
    const spanning = nodes.filter((n) => {
      const r = ranges.get(n.pointer);
      return r && doc.lineAt(r[0]).number <= line && doc.lineAt(r[1]).number >= line;
    });
    return spanning.slice(-1);
  }
  return nodes.filter((n) => [n.name, n.action, n.condition, n.type, n.pointer].some((v) => v && String(v).toLowerCase().includes(q)));
}

function find(next) {
  const list = matches($('find').value);
  const at = next && page.found ? (page.found.index + 1) % Math.max(list.length, 1) : 0;
  page.found = list.length ? { pointer: list[at].pointer, index: at } : null;
  $('find-info').textContent = !$('find').value.trim() ? '' : list.length ? `${at + 1} of ${list.length}` : 'no match';
  if (page.found) tree.focus(page.found.pointer);
  repaint();
}

// ---- export --------------------------------------------------------------------------------
function download(name, blob) {
  const a = h('a', { href: URL.createObjectURL(blob), download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
}

// The drawing as a PNG: the standalone SVG drawn on a canvas at twice its size, on white.
async function pngOf(svg) {
  const image = new Image();
  image.src = 'data:image/svg+xml;charset=utf-8,' + encodeURIComponent(svg);
  await image.decode();
  const canvas = h('canvas', { width: image.width * 2, height: image.height * 2 });
  const g = canvas.getContext('2d');
  g.fillStyle = '#fff';
  g.fillRect(0, 0, canvas.width, canvas.height);
  g.drawImage(image, 0, 0, canvas.width, canvas.height);
  return new Promise((resolve) => canvas.toBlob(resolve, 'image/png'));
}

async function exportAs(what) {
  const doc = text();
  if (what === 'svg' || what === 'png') {
    if (!tree.root) throw new Error('no tree is drawn');
    const svg = tree.standalone();
    if (what === 'svg') download('tree.svg', new Blob([svg], { type: 'image/svg+xml' }));
    else download('tree.png', await pngOf(svg));
  } else if (what === 'json') {
    let json = formatted(doc);
    if (isXml(doc)) {  // the JSON document the XML stands for, its subtrees expanded
      const r = await post('/export', doc, { format: 'json' }, null, true);
      if (!r.ok) throw new Error(`${r.json.title}: ${r.json.detail}`);
      json = r.json.detail;
    }
    download('tree.json', new Blob([json], { type: 'application/json' }));
  } else if (what === 'xml') {
    const r = await post('/export', doc);
    if (!r.ok) throw new Error(`${r.json.title}: ${r.json.detail}`);
    download('tree.xml', new Blob([r.json.detail], { type: 'application/xml' }));
  }
}

// ---- the page ------------------------------------------------------------------------------
for (const [k, e] of EXAMPLES.entries()) $('examples').append(h('option', { value: k }, e.name));
$('examples').addEventListener('change', () => {
  for (const menu of ['semantics', 'outcomes', 'max-failures']) $(menu).value = '';  // as the example says
  load(EXAMPLES[Number($('examples').value)].text);
});
$('format').addEventListener('click', () => {
  try {
    const pretty = formatted(text());
    if (pretty !== text()) editor.dispatch({ changes: { from: 0, to: editor.state.doc.length, insert: pretty } });
  } catch (e) {
    status(`cannot format: ${e.message}`, 'error');
  }
});
$('find').addEventListener('input', () => find(false));
$('find').addEventListener('keydown', (e) => {
  if (e.key === 'Enter') find(true);
});
$('export').addEventListener('change', async () => {
  const what = $('export').value;
  $('export').value = '';
  try {
    await exportAs(what);
  } catch (e) {
    status(`cannot export: ${e.message}`, 'error');
  }
});
// ← → step through the witness shown, unless the editor has the keys
document.addEventListener('keydown', (e) => {
  if (editor.hasFocus || $('witness').hidden || e.altKey || e.ctrlKey || e.metaKey) return;
  if (['INPUT', 'SELECT', 'TEXTAREA'].includes(document.activeElement?.tagName)) return;
  const button = { ArrowLeft: 'step-prev', ArrowRight: 'step-next' }[e.key];
  if (button && $(button)) {
    $(button).click();
    e.preventDefault();
  }
});
$('upload').addEventListener('change', async () => {
  const f = $('upload').files[0];
  if (f) load(await f.text());
  $('upload').value = '';
});
$('share').addEventListener('click', async () => {
  const link = await shareLink(text());
  history.replaceState(null, '', link);
  try {
    await navigator.clipboard.writeText(link);
    status('link copied: the document is in its fragment (#…), which browsers never send', 'ok');
  } catch {
    status('the link is in the address bar: the document is in its fragment (#…)', 'ok');
  }
});
$('semantics').addEventListener('change', solve);
$('outcomes').addEventListener('change', solve);
$('max-failures').addEventListener('change', solve);
$('solve').addEventListener('click', solve);
$('fit').addEventListener('click', () => tree.fit());
$('expand').addEventListener('click', () => { tree.expandAll(); repaint(); });

documentOfLink(location.hash).then((shared) => load(shared ?? EXAMPLES[0].text));
window.cbtreqPlayground = { load, tree, page, editor };  // for the browser test and the console
