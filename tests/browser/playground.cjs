// The playground in a real browser: starts `cbtreq serve`, opens GET / in headless Chromium
// (Debian's, driven by playwright-core) and does what a user does: the paper's example drawn
// with its five nodes and their kinds, R = ObjectFunctioning, a cube clicked and its plan lit
// step by step, ObjectFunctioning set to false and the failing node marked, broken documents
// (JSON and XML) shown at their line, diagnostics on the tree, compare, a shared link, a
// 1,000-node tree drawn (the time is printed, not asserted), and the helpers: the document's
// initial_state, "(edited)", Format, the legend, ← →, clickable diagnostics, a refused
// semantics greyed out with the tree kept. Screenshots of each step go to the directory given.
//   node playground.cjs CBTREQ_BINARY SCREENSHOT_DIR   (NODE_PATH: the build's web/node_modules)
'use strict';
const { spawn } = require('node:child_process');
const fs = require('node:fs');
const http = require('node:http');
const net = require('node:net');
const os = require('node:os');
const path = require('node:path');
const { chromium } = require('playwright-core');

const [binary, shots] = process.argv.slice(2);
const fs_paperCheck = fs.readFileSync(path.join(__dirname, '../../examples/paper_check_fails.json'), 'utf8');
const browserPath = process.env.CBTREQ_CHROMIUM || '/usr/bin/chromium';
fs.mkdirSync(shots, { recursive: true });

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures++;
}

function freePort() {
  return new Promise((resolve, reject) => {
    const s = net.createServer();
    s.listen(0, '127.0.0.1', () => { const { port } = s.address(); s.close(() => resolve(port)); });
    s.on('error', reject);
  });
}

function get(url, headers) {
  return new Promise((resolve, reject) => {
    http.get(url, { headers }, (res) => {
      const chunks = [];
      res.on('data', (c) => chunks.push(c));
      res.on('end', () => resolve({ status: res.statusCode, headers: res.headers, bytes: Buffer.concat(chunks).length }));
    }).on('error', reject);
  });
}

// Polls `predicate` in the page: playwright's waitForFunction evaluates a string, which the
// page's Content-Security-Policy (no 'unsafe-eval') rightly refuses.
async function waitUntil(page, predicate, timeout = 30000, arg = undefined) {
  const end = Date.now() + timeout;
  while (!(await page.evaluate(predicate, arg))) {
    if (Date.now() > end) throw new Error(`timed out waiting for ${predicate}`);
    await new Promise((r) => setTimeout(r, 50));
  }
}

// Picks an option of a <select> whose change handler starts a solve at once (it marks #status
// busy before returning), then waits for that solve to end. Waiting for a selector instead
// raced: the previous document's tree and answer often match it already.
async function choose(page, select, option) {
  await page.selectOption(select, option);
  await waitUntil(page, () => !document.querySelector('#status').classList.contains('busy'));
}

async function waitReady(base) {
  for (let k = 0; k < 100; k++) {
    try { if ((await get(`${base}/readyz`)).status === 200) return; } catch { /* not yet */ }
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error('cbtreq did not become ready');
}

// A tree of `count` nodes: sequences and fallbacks three wide, actions at the leaves.
function bigTree(count) {
  const conditions = Array.from({ length: 12 }, (_, k) => `c${k}`);
  const actions = {};
  conditions.forEach((c, k) => { actions[`A${k}`] = { pre: [c], post: [conditions[(k + 1) % 12]] }; });
  let made = 1;
  let leaf = 0;
  const queue = [];
  const root = { type: 'fallback', children: [] };
  queue.push(root);
  while (queue.length) {
    const n = queue.shift();
    for (let k = 0; k < 3 && made < count; k++) {
      made++;
      const inner = made + queue.length * 3 < count;
      const child = inner ? { type: made % 2 ? 'sequence' : 'fallback', children: [] }
                          : { type: 'action', action: `A${leaf++ % 12}` };
      n.children.push(child);
      if (inner) queue.push(child);
    }
    if (!n.children.length) { n.type = 'action'; n.action = `A${leaf++ % 12}`; delete n.children; }
  }
  return JSON.stringify({ conditions, actions, tree: root, options: { semantics: 'execution' } }, null, 1);
}

(async () => {
  const port = await freePort();
  const base = `http://127.0.0.1:${port}`;
  const server = spawn(binary, ['serve', '--port', String(port)], { stdio: ['ignore', 'ignore', 'inherit'] });
  const scratch = fs.mkdtempSync(path.join(os.tmpdir(), 'cbtreq-browser-'));
  let browser;
  try {
    await waitReady(base);

    let compressed = 0;
    for (const p of ['/', '/app.js', '/app.css']) {
      const r = await get(base + p, { 'Accept-Encoding': 'gzip' });
      check(r.status === 200 && r.headers['content-encoding'] === 'gzip', `GET ${p} is served gzip-compressed`);
      compressed += r.bytes;
    }
    console.log(`page size: ${compressed} bytes compressed`);
    check(compressed < 300 * 1024, 'the page loads in under 300 KB compressed');

    browser = await chromium.launch({
      executablePath: browserPath,
      args: ['--headless=new', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
             '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    });
    const context = await browser.newContext({ viewport: { width: 1600, height: 900 } });
    const page = await context.newPage();
    const foreign = [];
    page.on('request', (r) => { if (!r.url().startsWith(base) && !r.url().startsWith('data:')) foreign.push(r.url()); });
    const pageErrors = [];
    page.on('pageerror', (e) => pageErrors.push(e.message));
    // CSP violations and failed loads are console errors; the 400s and 422s of the broken documents are expected
    page.on('console', (m) => {
      if (m.type() === 'error' && !/status of (400|422) /.test(m.text())) pageErrors.push(`${m.text()} ${m.location().url || ''}`);
    });
    const shot = (name) => page.screenshot({ path: path.join(shots, `${name}.png`) });
    const classes = (pointer) => page.$eval(`#tree .node[data-pointer="${pointer}"]`, (g) => [...g.classList]);

    // 1. the paper's example, drawn
    await page.goto(base + '/');
    await page.waitForSelector('code.formula');
    const kinds = await page.$$eval('#tree .node', (gs) => gs.map((g) => `${g.dataset.pointer} ${g.dataset.kind}`));
    check(kinds.length === 5, `the paper's tree has 5 nodes drawn (${kinds.length})`);
    check(JSON.stringify(kinds.sort()) === JSON.stringify([
      '/tree sequence', '/tree/children/0 fallback', '/tree/children/0/children/0 condition',
      '/tree/children/0/children/1 action', '/tree/children/1 action'].sort()), `with the right kinds: ${kinds.join(', ')}`);
    const formula = await page.textContent('code.formula');
    check(formula === 'ObjectFunctioning', `the formula reads ObjectFunctioning (${formula})`);
    const shapes = await page.$$eval('#tree .node', (gs) => new Set(gs.map((g) => [...g.classList].find((c) => c.startsWith('shape-')))).size);
    check(shapes === 3, 'controls, actions and conditions are drawn in three different shapes');
    await shot('01-paper');
    const selected = () => page.evaluate(() => {
      const { state } = window.cbtreqPlayground.editor;
      const { from, to } = state.selection.main;
      return { text: state.sliceDoc(from, to), line: state.doc.lineAt(from).number };
    });
    await page.click('#tree .node[data-pointer="/tree/children/1"]');
    const picked = await selected();
    check(picked.text === '{"type": "action", "action": "UseObject"}', `clicking a node selects its value in the document (${picked.text})`);

    await choose(page, '#examples', { label: 'paper.xml — the same in BT.CPP XML' });
    await waitUntil(page, () => document.querySelector('#tree-info').textContent === '5 nodes' &&
                                document.querySelector('.cm-content').textContent.includes('BTCPP_format'));
    await page.click('#tree .node[data-pointer="/tree/children/1"]');
    const xmlPicked = await selected();
    check(xmlPicked.line === 8 && xmlPicked.text.includes('UseObject'), `in XML, its element's line (${xmlPicked.line}: ${xmlPicked.text.trim()})`);
    await choose(page, '#examples', { label: 'paper.json — the paper’s example' });
    await page.waitForSelector('table.dnf tr[data-cube="0"]');

    // 2. a cube clicked: its plan lit, step by step
    await page.click('table.dnf tr[data-cube="0"]');
    await page.waitForSelector('#witness:not([hidden])');
    const lit = await page.$$eval('#tree .node.in-witness', (gs) => gs.map((g) => g.dataset.pointer).sort());
    check(JSON.stringify(lit) === JSON.stringify(['/tree/children/0/children/1', '/tree/children/1']),
      `the cube's plan is lit: PassObject then UseObject (${lit.join(', ')})`);
    check((await classes('/tree/children/0/children/1')).includes('current'), 'step 1 is PassObject');
    await shot('02-cube-step1');
    await page.click('#step-next');
    check((await classes('/tree/children/1')).includes('current') &&
          !(await classes('/tree/children/0/children/1')).includes('current'), 'step 2 is UseObject');
    await shot('03-cube-step2');

    // 3. ObjectFunctioning false: the verdict fails and the failing node is marked
    await page.click('.toggle3[data-condition="ObjectFunctioning"] button[data-value="false"]');
    await page.waitForSelector('#verdict.fails');
    check((await page.textContent('#verdict')).startsWith('fails'), 'the verdict reads "fails"');
    check((await classes('/tree/children/1')).includes('failing'), 'UseObject is marked as the failing node');
    const badge = await page.textContent('#tree .node.failing .badge');
    check(badge.includes('ObjectFunctioning'), `with its false literal (${badge})`);
    const why = await page.$$eval('#verdict ul.why li', (ls) => ls.map((l) => l.textContent));
    check(why.length === 1 && why[0].includes('action UseObject') && why[0].includes('needs ObjectFunctioning'),
      `why it fails, in words (${why.join(' | ')})`);
    const fixes = await page.$$eval('#verdict button.fix', (bs) => bs.map((b) => b.textContent));
    check(JSON.stringify(fixes) === JSON.stringify(['flip ObjectFunctioning']), `the nearest fix is offered (${fixes.join(', ')})`);
    await shot('04-state-fails');
    await page.click('#verdict button.fix');
    await page.waitForSelector('#verdict.holds');
    check((await page.getAttribute('.toggle3[data-condition="ObjectFunctioning"] button[data-value="true"]', 'aria-pressed')) === 'true',
      'the fix clicked: ObjectFunctioning true, and the verdict turns to "holds"');

    // the same under the execution semantics: a run, each ticked node coloured by its status
    await choose(page, '#semantics', 'execution');
    await waitUntil(page, () => document.querySelector('#answer h3') && document.querySelector('#answer h3').textContent.includes('execution'));
    await page.click('table.dnf tr[data-cube="0"]');
    await page.waitForSelector('#witness:not([hidden])');
    const ran = await page.$$eval('#tree .node.success', (gs) => gs.map((g) => g.dataset.pointer).sort());
    check(ran.includes('/tree') && ran.includes('/tree/children/1'), `execution: the cube's run is lit, its nodes coloured by what they returned (${ran.join(', ')})`);
    await page.click('.toggle3[data-condition="ObjectFunctioning"] button[data-value="false"]');
    await page.waitForSelector('#verdict.fails');
    check((await classes('/tree/children/1')).includes('failing') && (await classes('/tree')).includes('failure'),
      'execution: the failing run marks UseObject and the root failed');
    const whyRun = await page.$$eval('#verdict ul.why li', (ls) => ls.map((l) => l.textContent));
    check(whyRun.length === 2 && whyRun[0].startsWith('sequence') && whyRun[1].includes('action UseObject at step'),
      `execution: why, from the root down to the blocker (${whyRun.join(' | ')})`);
    await shot('04b-execution-state-fails');
    await page.click('.toggle3[data-condition="ObjectFunctioning"] button[data-value="free"]');
    await choose(page, '#semantics', '');
    await waitUntil(page, () => document.querySelector('#answer h3') && document.querySelector('#answer h3').textContent.includes('plans'));

    // 4. a malformed document: the error at its line in the editor
    const upload = async (name, content) => {
      const file = path.join(scratch, name);
      fs.writeFileSync(file, content);
      await page.setInputFiles('#upload', file);
    };
    const errorLine = () => page.$$eval('.cm-line', (ls) => ls.findIndex((l) => l.querySelector('.cm-lintRange-error')) + 1);
    await upload('broken.json', '{\n  "conditions": ["a"],\n  "actions": {},\n  "tree": {"type": "action", "action": "A",}\n}\n');
    await page.waitForSelector('#problem:not([hidden])');
    const problem = await page.textContent('#problem');
    check(problem.includes('Malformed JSON') && problem.includes('line 4'), `the problem is shown in words: ${problem.slice(0, 90)}`);
    check(await errorLine() === 4, `the editor marks line 4 (${await errorLine()})`);
    await shot('05-malformed-json');
    await upload('unknown.json', '{\n  "conditions": ["a"],\n  "actions": {"A": {"pre": ["a"], "post": []}},\n  "tree": {"type": "sequence", "children": [\n    {"type": "action", "action": "A"},\n    {"type": "action", "action": "B"}]}\n}\n');
    await waitUntil(page, () => document.querySelector('#problem').textContent.includes('/tree/children/1'));
    check(await errorLine() === 6, `an unknown action is marked at its pointer's line 6 (${await errorLine()})`);
    await upload('broken.xml', '<root BTCPP_format="4">\n <BehaviorTree ID="Main">\n  <Sequence>\n   <Foo>\n  </Sequence>\n </BehaviorTree>\n</root>\n');
    await waitUntil(page, () => document.querySelector('#problem').textContent.includes('Malformed XML'));
    check(await errorLine() === 4, `malformed XML is marked at line 4, the element left open (${await errorLine()})`);
    await shot('06-malformed-xml');
    const tooLarge = JSON.parse(fs.readFileSync(path.join(__dirname, '../../examples/exec_explain.json'), 'utf8'));
    tooLarge.options = { ...tooLarge.options, max_cubes: 1 };
    await upload('circuit.json', JSON.stringify(tooLarge, null, 2));
    await waitUntil(page, () => document.querySelector('#answer').textContent.includes('the answer is its circuit'));
    check((await page.textContent('#answer')).includes('7 nodes'), 'past max_cubes an execution answer is its circuit, 7 nodes');
    tooLarge.options = { ...tooLarge.options, semantics: 'plans' };
    await upload('too-large.json', JSON.stringify(tooLarge, null, 2));
    await waitUntil(page, () => document.querySelector('#problem').textContent.includes('Result too large'));
    check(await page.$$eval('#tree .node', (gs) => gs.length) > 0, 'a valid tree whose R is over max_cubes stays drawn beside its problem');

    // 5. diagnostics as markers on the tree
    await choose(page, '#examples', { label: 'plans_dead_branch.json — dead nodes' });
    await page.waitForSelector('#diagnostics li');
    const codes = await page.$$eval('#diagnostics li', (ls) => ls.map((l) => l.dataset.code));
    const marked = await page.$$eval('#tree .node.finding', (gs) => gs.map((g) => g.dataset.pointer));
    check(codes.length > 0 && marked.length > 0, `diagnostics listed (${codes.join(', ')}) and marked on the tree (${marked.join(', ')})`);
    await shot('07-diagnostics');

    // 5b. a typo in a declared condition: a warning listed and marked in the editor, the answer still given
    await choose(page, '#examples', { label: 'typo.json — a typo the warnings catch' });
    await page.waitForSelector('#warnings li');
    check((await page.textContent('#warnings li')).includes("did you mean 'ObjectNear'"), 'the typo is a warning naming the condition meant');
    await waitUntil(page, () => document.querySelectorAll('.cm-lintRange-warning').length > 0);
    check((await page.textContent('.cm-lintRange-warning')).includes('ObjectNeer'), 'the editor marks the typo as a warning');
    check((await page.textContent('#answer code.formula')).includes('ObjectNeer'), 'the answer is given, with the typo as a condition');

    // 6. compare shows the two difference sets
    await choose(page, '#examples', { label: 'exec_fallback_effects.json — plans vs execution' });
    await choose(page, '#semantics', 'compare');
    await page.waitForSelector('#only_plans');
    check((await page.textContent('#only_plans code.formula')) === 'p & !q & r', 'compare: only_plans reads p & !q & r');
    check((await page.textContent('#only_execution code.formula')) === 'false', 'compare: only_execution is false');
    check((await page.textContent('#only_plans h3')).startsWith('States where a plan succeeds but the tick fails'), 'compare: headings in words');
    await waitUntil(page, () => !!document.querySelector('#tree .node.failing'));
    const parting = await page.$$eval('#tree .node.failing', (gs) => gs.map((g) => `${g.dataset.pointer} ${g.textContent}`));
    check(parting.length > 0 && parting.every((p) => p.includes('≠')) && !(await page.isHidden('#witness')),
      `compare: where plans and execution part is marked on the tree, for the first cube (${parting.join(', ')})`);
    await page.click('#only_plans tr.pick');
    await waitUntil(page, () => document.querySelector('#only_plans tr.pick.selected'));
    check((await page.textContent('#witness h3')).startsWith('a plan succeeds, the tick fails') &&
          (await page.$$eval('#tree .node.in-witness', (gs) => gs.length)) > 0,
      'compare: a row of only_plans clicked shows its plan and the run that fails');
    await shot('08-compare');
    await choose(page, '#semantics', '');

    // 6b. actions that fail: the document's robust answer with its fragile states, then the menus
    await choose(page, '#examples', { label: 'exec_outcomes_nav2.json — actions that fail' });
    await page.waitForSelector('#fragile');
    check((await page.textContent('#answer .requirements code.formula')) === '!Blocked', 'robust, one failure: R = !Blocked');
    check((await page.textContent('#fragile code.formula')) === 'Blocked', 'fragile: Blocked, the states one failure breaks');
    check(await page.$$eval('#tree .node', (gs) => gs.some((g) => g.textContent.includes('⚡'))), 'the actions that may fail are marked');
    const fractions = await page.$$eval('#k-profile tbody tr', (rs) => rs.map((r) => r.children[2].textContent).join(' '));
    check(fractions === '100.0% 50.0% 0.0%', `the failure profile: all, half, none of the states survive 0, 1, 2 failures (${fractions})`);
    check((await page.textContent('#diagnostics')).includes('recovery-never-helps'),
      'the diagnostics under robust name the recovery that never helps');
    await page.click('#fragile tr.pick');
    await waitUntil(page, () => !document.querySelector('#witness').hidden);
    check((await page.textContent('#witness h3')).startsWith('fragile cube 1: the failure schedule'),
      'a fragile row shows the failure schedule that breaks it');
    const scheduleSteps = Number((await page.textContent('#step-label')).split(' of ')[1]);
    for (let i = 1; i < scheduleSteps && !(await page.$('#tree .node.failing')); i++) await page.click('#step-next');
    check(!!(await page.$('#tree .node.failing')) && (await page.textContent('#witness li.current')).includes('⚡'),
      'stepping through the schedule lights the failing tick on the tree');
    await shot('08b-outcomes');
    await choose(page, '#max-failures', '2');
    await waitUntil(page, () => document.querySelector('#answer h3').textContent.includes('at most 2'));
    check((await page.textContent('#answer .requirements code.formula')) === 'false', 'robust, two failures: R = false');
    await choose(page, '#outcomes', 'possible');
    await waitUntil(page, () => document.querySelector('#answer h3').textContent.includes('possible'));
    check((await page.textContent('#answer .requirements code.formula')) === 'true', 'possible: R = true');
    check(!(await page.$('#fragile')), 'no fragile states under possible');
    await choose(page, '#outcomes', '');
    await choose(page, '#max-failures', '');

    // 7. a shared link opens the same document
    await choose(page, '#examples', { label: 'door_assume.json — domain assumptions' });
    await page.waitForSelector('code.formula');
    await page.click('#share');
    await waitUntil(page, () => location.hash.startsWith('#doc='));
    const link = await page.evaluate(() => location.href);
    const original = await page.evaluate(() => window.cbtreqPlayground.page && document.querySelector('.cm-content').innerText);
    const other = await context.newPage();
    await other.goto(link);
    await other.waitForSelector('code.formula');
    const reopened = await other.evaluate(() => document.querySelector('.cm-content').innerText);
    check(reopened === original && link.length < 4000, 'the shared link (document in the fragment) opens the same document');
    await other.close();

    // 8. a 1,000-node tree: drawn collapsed below a level first, then all of it
    const started = Date.now();
    await upload('big.json', bigTree(1000));
    await waitUntil(page, () => document.querySelector('#tree-info').textContent.startsWith('1000 nodes'), 60000);
    const wall = Date.now() - started;
    const first = await page.$$eval('#tree .node', (gs) => gs.length);
    const scaleOf = () => page.$eval('#tree .layer', (g) => Number(/scale\(([^)]+)\)/.exec(g.getAttribute('transform'))[1]));
    check(first < 1000 && (await scaleOf()) >= 0.55, `it opens folded to the levels that fit at a legible scale (${first} nodes drawn, scale ${(await scaleOf()).toFixed(2)})`);
    await page.waitForSelector('#answer table.dnf', { timeout: 60000 });
    const wideHead = await page.$$eval('#answer table.dnf thead th', (ths) => ths.map((t) => t.textContent));
    check(JSON.stringify(wideHead) === '["#","cube"]', `over 12 conditions the DNF is written as literals, one column (${wideHead.join(', ')})`);
    await shot('09-big-tree');
    await page.click('#expand');
    await waitUntil(page, () => document.querySelectorAll('#tree .node').length === 1000);
    const drawMs = await page.$eval('#tree', (s) => Number(s.dataset.drawMs));
    console.log(`1,000-node tree: ${wall} ms from upload to the tree on screen; all 1,000 nodes drawn in ${drawMs.toFixed(1)} ms (layout and SVG)`);
    check(true, 'expand all draws every node of the 1,000-node tree');
    await shot('10-big-tree-expanded');
    // zoomed out, the toggle is a speck under its neighbours: clicked as after zooming in
    await page.dispatchEvent('#tree .node[data-pointer="/tree/children/0"] .toggle', 'click');
    const after = await page.$$eval('#tree .node', (gs) => gs.length);
    check(after < 1000, `collapsing a subtree hides its nodes (${after} drawn)`);
    await page.mouse.move(800, 400);
    await page.mouse.wheel(0, -600);
    const zoomed = await page.$eval('#tree .layer', (g) => g.getAttribute('transform'));
    check(/scale\((?!0\.3\))/.test(zoomed), `the wheel zooms (${zoomed})`);
    await shot('11-big-tree-collapsed-zoomed');

    // 8b. 300 and 900 nodes: legible, found, fitted, with a minimap while they do not fit
    const inView = () => page.evaluate(() => {
      const v = document.querySelector('#tree').getBoundingClientRect();
      const t = document.querySelector('#tree .layer').getBoundingClientRect();
      return t.left >= v.left - 1 && t.right <= v.right + 1 && t.top >= v.top - 1 && t.bottom <= v.bottom + 1;
    });
    for (const count of [300, 900]) {
      await upload(`big-${count}.json`, bigTree(count));
      await waitUntil(page, (n) => document.querySelector('#tree-info').textContent.startsWith(`${n} nodes`), 60000, count);
      check((await scaleOf()) >= 0.55 && (await inView()), `${count} nodes: drawn at a legible scale (${(await scaleOf()).toFixed(2)}), folded to fit the view`);
      await page.fill('#find', 'A7');
      await waitUntil(page, () => /^1 of \d+$/.test(document.querySelector('#find-info').textContent));
      const foundInView = () => page.evaluate(() => {
        const g = document.querySelector('#tree .node.found');
        if (!g) return false;
        const v = document.querySelector('#tree').getBoundingClientRect();
        const r = g.getBoundingClientRect();
        return r.left >= v.left && r.right <= v.right && r.top >= v.top && r.bottom <= v.bottom;
      });
      check((await page.textContent('#tree .node.found text')) === 'A7' && (await foundInView()),
        `${count} nodes: find by ID shows the first A7, unfolded, in the middle of the view (${await page.textContent('#find-info')})`);
      await page.press('#find', 'Enter');
      check((await page.textContent('#find-info')).startsWith('2 of '), `${count} nodes: Enter goes to the next match`);
      const deep = '/tree/children/2/children/1/children/0/children/2';
      await page.fill('#find', deep);
      await waitUntil(page, () => !!document.querySelector('#tree .node.found'));
      check((await page.getAttribute('#tree .node.found', 'data-pointer')) === deep && (await foundInView()),
        `${count} nodes: find by pointer unfolds a deep node and shows it`);
      const doc = bigTree(count);
      const line = doc.slice(0, doc.indexOf('"action": "A5"', doc.indexOf('"tree"'))).split('\n').length;
      await page.fill('#find', String(line));
      await waitUntil(page, () => !!document.querySelector('#tree .node.found'));
      check((await page.textContent('#tree .node.found text')) === 'A5',
        `${count} nodes: find by line shows the node written there (line ${line}: ${await page.getAttribute('#tree .node.found', 'data-pointer')})`);
      await page.fill('#find', '');
      await page.click('#expand');
      await waitUntil(page, (n) => document.querySelectorAll('#tree .node').length === n, 30000, count);
      check(await page.isVisible('svg.minimap') && !!(await page.$('svg.minimap rect.frame')),
        `${count} nodes: all drawn, past the view, the minimap shows where the view is`);
      await page.click('svg.minimap', { position: { x: 5, y: 5 } });
      await page.click('#fit');
      check((await scaleOf()) >= 0.55 && (await inView()) && !(await page.isVisible('svg.minimap')),
        `${count} nodes: Fit folds what does not fit at a legible scale and fits the rest (${await page.$$eval('#tree .node', (gs) => gs.length)} drawn)`);
      await shot(`11b-tree-${count}`);
    }

    // 8c. <SubTree>s fold as units, named by their ID
    const leg = '<Fallback><Action ID="Go"/><Action ID="Wait"/><Action ID="Stop"/></Fallback>';
    await upload('subtrees.xml', `<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main"><Sequence>${'<SubTree ID="Leg"/>'.repeat(8)}</Sequence></BehaviorTree>
  <BehaviorTree ID="Leg"><Sequence>${leg.repeat(3)}</Sequence></BehaviorTree>
  <TreeNodesModel><Action ID="Go" pre="" post=""/><Action ID="Wait" pre="" post=""/><Action ID="Stop" pre="" post=""/></TreeNodesModel>
</root>`);
    await waitUntil(page, () => document.querySelector('#tree-info').textContent.startsWith('105 nodes'));
    const folded = await page.$$eval('#tree .node.collapsed > text', (ts) => ts.map((t) => t.textContent));
    check(folded.length === 8 && folded.every((t) => t.startsWith('⧉ Leg')), `the subtrees are folded as units with their ID (${folded.length}: ${folded[0]})`);

    // 9. the document's own state, the example menu, Format, the legend, keys, clickable findings
    await choose(page, '#outcomes', 'robust');
    await choose(page, '#examples', { label: 'paper_check_fails.json — a state outside R' });
    check(await page.$eval('#outcomes', (s) => s.value) === '', 'picking an example resets the menus to "as the document says"');
    await page.waitForSelector('#verdict.fails');
    check((await page.getAttribute('.toggle3[data-condition="ObjectFunctioning"] button[data-value="false"]', 'aria-pressed')) === 'true',
      'the state panel starts from the document\'s initial_state (ObjectFunctioning false), and checks it');
    const menuLabel = () => page.$eval('#examples', (s) => s.options[s.selectedIndex].textContent);
    check(!(await menuLabel()).includes('(edited)'), 'the example as loaded is not "(edited)"');
    await page.evaluate(() => {
      const e = window.cbtreqPlayground.editor;
      e.dispatch({ changes: { from: 0, to: e.state.doc.length, insert: JSON.stringify(JSON.parse(e.state.doc.toString())) } });
    });
    check((await menuLabel()).endsWith('(edited)'), `once the document differs, the menu says so (${await menuLabel()})`);
    await page.click('#format');
    const pretty = await page.evaluate(() => window.cbtreqPlayground.editor.state.doc.toString());
    check(pretty.split('\n').length > 20 && pretty.includes('\n  "conditions": [') && JSON.stringify(JSON.parse(pretty)) === JSON.stringify(JSON.parse(fs_paperCheck)),
      'Format pretty-prints the JSON, the same document');
    await upload('ugly.xml', fs.readFileSync(path.join(__dirname, '../../examples/paper.xml'), 'utf8').replace(/\n\s*/g, ''));
    await page.waitForSelector('code.formula');
    await page.click('#format');
    await waitUntil(page, () => window.cbtreqPlayground.editor.state.doc.lines > 10);
    await waitUntil(page, () => !document.querySelector('#status').classList.contains('busy') && !!document.querySelector('code.formula'));
    const xmlPretty = await page.evaluate(() => window.cbtreqPlayground.editor.state.doc.toString());
    check(/\n {4}<Sequence/.test(xmlPretty) && (await page.textContent('#answer code.formula')) === 'ObjectFunctioning',
      'Format indents the XML one element per line, and the answer stays R = ObjectFunctioning');
    await page.click('#legend summary');
    check(await page.isVisible('#legend .legend-body') && (await page.textContent('#legend')).includes('fallback'),
      'the legend explains the shapes and colours');
    await page.click('#legend summary');
    await choose(page, '#examples', { label: 'paper.json — the paper’s example' });
    check(await page.$$eval('#pick-hint', (ps) => ps.length) === 1, '"click a row to see its plan" is said once');
    await page.click('table.dnf tr[data-cube="0"]');
    await page.waitForSelector('#witness:not([hidden])');
    await page.keyboard.press('ArrowRight');
    check((await page.textContent('#step-label')) === 'step 2 of 2', '→ steps the witness forward');
    await page.keyboard.press('ArrowLeft');
    check((await page.textContent('#step-label')) === 'step 1 of 2', '← steps it back');
    // export: the drawing as SVG (styles inlined) and PNG, the document as JSON and as BT.CPP XML
    const saved = async (what) => {
      const [file] = await Promise.all([page.waitForEvent('download'), page.selectOption('#export', what)]);
      return { name: file.suggestedFilename(), bytes: fs.readFileSync(await file.path()) };
    };
    const svgFile = await saved('svg');
    const svgText = svgFile.bytes.toString('utf8');
    check(svgFile.name === 'tree.svg' && svgText.startsWith('<svg') && svgText.includes('UseObject') && /style="fill:/.test(svgText),
      `the drawing exports as a standalone SVG (${svgFile.bytes.length} bytes)`);
    const pngFile = await saved('png');
    fs.writeFileSync(path.join(shots, '13-exported.png'), pngFile.bytes);
    check(pngFile.name === 'tree.png' && pngFile.bytes.subarray(1, 4).toString() === 'PNG', `and as a PNG (${pngFile.bytes.length} bytes)`);
    const jsonFile = await saved('json');
    check(jsonFile.name === 'tree.json' && JSON.parse(jsonFile.bytes.toString()).tree.type === 'sequence', 'the document exports as JSON');
    const xmlFile = await saved('xml');
    check(xmlFile.name === 'tree.xml' && xmlFile.bytes.toString().includes('<BehaviorTree'), 'and as BT.CPP XML (POST /export)');
    // an XML document exports as the JSON document it stands for, which answers the same
    await choose(page, '#examples', { label: 'nav2_navigate.xml — a Nav2 tree' });
    await waitUntil(page, () => !document.querySelector('#status').classList.contains('busy') && !!document.querySelector('code.formula'));
    const xmlAnswer = await page.textContent('#answer code.formula');
    const fromXml = await saved('json');
    const exported = JSON.parse(fromXml.bytes.toString());
    check(!!exported.tree && !!exported.actions && !('btcpp_xml' in exported), `an XML document exports as JSON (POST /export?format=json, ${fromXml.bytes.length} bytes)`);
    await page.evaluate(() => { window.cbtreqPlayground.page.answer = null; });  // the XML's answer is in
    await upload('exported.json', fromXml.bytes.toString());
    await waitUntil(page, () => !!window.cbtreqPlayground.page.answer);
    await waitUntil(page, () => !document.querySelector('#status').classList.contains('busy') && !!document.querySelector('code.formula'));
    check((await page.textContent('#answer code.formula')) === xmlAnswer, `and the JSON answers as the XML did (${xmlAnswer.slice(0, 60)})`);
    await choose(page, '#examples', { label: 'plans_dead_branch.json — dead nodes' });
    await page.waitForSelector('#diagnostics li.pick');
    const finding = await page.$eval('#diagnostics li.pick', (l) => l.textContent);
    await page.click('#diagnostics li.pick');
    const inEditor = await page.evaluate(() => {
      const e = window.cbtreqPlayground.editor;
      const r = e.state.selection.main;
      return e.state.sliceDoc(r.from, r.to);
    });
    check(inEditor.startsWith("{") && inEditor.includes("\"type\""), `a diagnostic clicked selects its node in the document (${finding.slice(0, 40)}: ${inEditor.slice(0, 40)})`);
    await upload('refused.json', JSON.stringify({ actions: { A: { pre: [], post: [] } },
      tree: { type: 'sequence', children: [{ type: 'repeat', count: 2, child: { type: 'action', action: 'A' } }] },
      options: { semantics: 'plans' } }, null, 2));
    await page.waitForSelector('#problem:not([hidden])');
    await waitUntil(page, () => document.querySelectorAll('#tree .node').length === 3);
    const refusing = await page.$$eval('#tree .node.failing', (gs) => gs.map((g) => g.dataset.pointer));
    check(refusing.length === 1 && refusing[0] === '/tree/children/0', `a document plans refuses keeps its tree drawn, the refusing node marked (${refusing.join(', ')})`);
    await waitUntil(page, () => document.querySelector('#semantics option[value="plans"]').disabled);
    check((await page.getAttribute('#semantics option[value="plans"]', 'title')).includes('decorator'),
      'the semantics menu greys out plans, saying why');
    await shot('12-refused-semantics');

    check(foreign.length === 0, `no request leaves this server (${foreign.join(', ')})`);
    check(pageErrors.length === 0, `no script error, no Content-Security-Policy violation (${pageErrors.join('; ')})`);
  } catch (e) {
    console.log(`FAIL ${e.stack || e}`);
    failures++;
  } finally {
    if (browser) await browser.close();
    server.kill('SIGTERM');
    fs.rmSync(scratch, { recursive: true, force: true });
  }
  console.log(failures ? `${failures} check(s) failed; screenshots in ${shots}` : `all checks passed; screenshots in ${shots}`);
  process.exit(failures ? 1 : 0);
})();
