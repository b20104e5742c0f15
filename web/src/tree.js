// The tree as SVG: a tidy layout (d3-hierarchy), node kinds drawn in the vocabulary of
// BehaviorTree.CPP and Groot (-> sequence, ? fallback, parallel, decorators, actions and
// conditions), subtrees that collapse, pan and zoom. Marks (a witness, a run, a failing node,
// findings) are classes on a node's group, keyed by the node's JSON Pointer, so they survive a
// redraw.
import { hierarchy, tree as tidyTree } from 'd3-hierarchy';

const NS = 'http://www.w3.org/2000/svg';
const ROW = 74;
const HEIGHT = 34;
const GAP = 14;
const MAX_SHOWN = 400;  // nodes drawn at first; the rest behind collapsed subtrees
const LEGIBLE = 0.55;   // the smallest scale at which a label is read: a tree is folded, never shrunk past it
const MINIMAP = { width: 180, height: 110 };

const CONTROLS = {
  sequence: '→', fallback: '?', parallel: '⇉', parallel_all: '⇉ all', if_then_else: 'if',
  reactive_sequence: '⟳→', reactive_fallback: '⟳?', sequence_with_memory: '→*', while_do_else: 'while',
  recovery: 'recovery', pipeline_sequence: '⟳→ pipeline', round_robin: 'round robin',
};
const DECORATORS = {
  inverter: '¬ inverter', force_success: 'force success', force_failure: 'force failure',
  repeat: 'repeat', retry: 'retry',
};

function shapeOf(type) {
  if (type in CONTROLS) return 'control';
  if (type in DECORATORS) return 'decorator';
  if (type === 'action' || type === 'condition') return type;
  return 'constant';  // always_success, always_failure
}

function labelOf(n) {
  if (n.subtree) return `⧉ ${n.subtree}: ${ownLabel(n)}`;  // a <SubTree>'s root: folded as a unit
  return ownLabel(n);
}

function ownLabel(n) {
  const name = n.name ? ` ${n.name}` : '';
  if (n.type === 'recovery') return `${CONTROLS.recovery} ×${n.number_of_retries}${name}`;
  if (n.type in CONTROLS) return CONTROLS[n.type] + name;
  if (n.type === 'repeat' || n.type === 'retry') return `${n.type} ×${n.count}${name}`;
  if (n.type in DECORATORS) return DECORATORS[n.type] + name;
  if (n.type === 'action') {  // ⚡: it may fail (outcomes robust and possible)
    const label = n.name && n.name !== n.action ? `${n.name} (${n.action})` : n.action;
    return n.may_fail ? `${label} ⚡` : label;
  }
  if (n.type === 'condition') return n.name ? `${n.name} (${n.condition})` : n.condition;
  return n.type.replace('_', ' ') + name;
}

function tooltipOf(n) {
  const label = labelOf(n);
  const lines = [[...label].length > MAX_LABEL ? label : `${n.type}${n.name ? ` "${n.name}"` : ''}`, n.pointer];
  if (n.line) lines.push(n.file ? `${n.file}:${n.line}` : `line ${n.line}`);
  if (n.type === 'action') {
    lines.push(`pre: ${n.pre.length ? n.pre.join(', ') : '(none)'}`);
    lines.push(`post: ${n.post.length ? n.post.join(', ') : '(none)'}`);
    if (n.may_fail) lines.push(`may fail, then: ${n.post_fail && n.post_fail.length ? n.post_fail.join(', ') : '(nothing)'}`);
  }
  if (n.type === 'condition') lines.push(`tests ${n.condition}`);
  if (n.success_threshold !== undefined) lines.push(`success threshold ${n.success_threshold}`);
  if (n.failure_threshold !== undefined) lines.push(`failure threshold ${n.failure_threshold}`);
  if (n.max_failures !== undefined) lines.push(`max failures ${n.max_failures}`);
  if (n.number_of_retries !== undefined) lines.push(`retries ${n.number_of_retries}`);
  if (n.wrap_around !== undefined) lines.push(`wrap around: ${n.wrap_around}`);
  return lines.join('\n');
}

function el(name, attrs = {}, parent = null) {
  const e = document.createElementNS(NS, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (parent) parent.appendChild(e);
  return e;
}

// Labels are cut to MAX_LABEL characters (with an ellipsis), as in `cbtreq render`'s pictures.
const MAX_LABEL = 32;

function shownLabel(label) {
  const chars = [...label];
  return chars.length <= MAX_LABEL ? label : chars.slice(0, MAX_LABEL - 1).join('') + '…';
}

function widthOf(label) {
  return Math.max([...label].length * 7.2 + 22, 46);
}

function outline(shape, w, parent) {
  const h = HEIGHT;
  if (shape === 'condition') return el('rect', { x: -w / 2, y: 0, width: w, height: h, rx: h / 2 }, parent);
  if (shape === 'decorator') {
    const c = 9;
    const d = `M${-w / 2 + c},0 H${w / 2 - c} L${w / 2},${h / 2} L${w / 2 - c},${h} H${-w / 2 + c} L${-w / 2},${h / 2} Z`;
    return el('path', { d }, parent);
  }
  return el('rect', { x: -w / 2, y: 0, width: w, height: h, rx: shape === 'action' ? 7 : 2 }, parent);
}

export class TreeView {
  // onPick(node) is called with a node's data when it is clicked (not dragged).
  constructor(svg, info, onPick = () => {}) {
    this.svg = svg;
    this.info = info;
    this.onPick = onPick;
    this.root = null;
    this.collapsed = new Set();
    this.marks = new Map();
    this.groups = new Map();
    this.view = { x: 0, y: 0, k: 1 };
    this.layer = el('g', { class: 'layer' }, svg);
    this.minimap = el('svg', { class: 'minimap', width: MINIMAP.width, height: MINIMAP.height });
    svg.parentNode.appendChild(this.minimap);
    this.minimap.addEventListener('click', (ev) => this.minimapClick(ev));
    this.listenPanZoom();
  }

  // Draws `tree` (the nested nodes of POST /validate's "tree"). A large tree starts collapsed
  // below the deepest level that keeps it to about MAX_SHOWN nodes; "expand all" draws it all.
  show(tree) {
    this.data = tree;
    this.collapsed.clear();
    const byDepth = [];
    const stack = [[tree, 0]];
    while (stack.length) {
      const [n, depth] = stack.pop();
      (byDepth[depth] = byDepth[depth] || []).push(n);
      for (const c of n.children || []) stack.push([c, depth + 1]);
    }
    this.total = byDepth.reduce((sum, level) => sum + level.length, 0);
    let shown = 0;
    for (let depth = 0; depth < byDepth.length; depth++) {
      shown += byDepth[depth].length;
      if (shown > MAX_SHOWN && depth > 0) {
        for (const n of byDepth[depth - 1]) if (n.children && n.children.length) this.collapsed.add(n.pointer);
        break;
      }
    }
    this.draw();
    this.fit();
  }

  // The drawn tree's extent in layout units.
  extent() {
    const xs = this.root.descendants();
    return {
      minX: Math.min(...xs.map((d) => d.x - d.width / 2)) - 20,
      maxX: Math.max(...xs.map((d) => d.x + d.width / 2)) + 20,
      maxY: Math.max(...xs.map((d) => d.y)) + HEIGHT + 30,
    };
  }

  // Whether the drawn tree fits the view at a legible scale.
  fitsLegibly() {
    const { minX, maxX, maxY } = this.extent();
    const box = this.svg.getBoundingClientRect();
    return (maxX - minX) * LEGIBLE <= box.width && (maxY + 20) * LEGIBLE <= box.height;
  }

  // Folds the <SubTree>s first, as units, then the deepest drawn level of parents, again and
  // again, until the rest fits the view at a legible scale or only the root's children are left.
  foldToFit() {
    let changed = false;
    const subtrees = this.root.descendants().filter((d) => d.depth > 0 && d.data.subtree && d.children);
    if (subtrees.length && !this.fitsLegibly()) {
      for (const d of subtrees) this.collapsed.add(d.data.pointer);
      this.draw();
      changed = true;
    }
    while (!this.fitsLegibly()) {
      const drawn = this.root.descendants();
      const deepest = Math.max(...drawn.map((d) => d.depth));
      if (deepest <= 1) break;
      for (const d of drawn) if (d.depth === deepest - 1 && d.children) this.collapsed.add(d.data.pointer);
      this.draw();
      changed = true;
    }
    return changed;
  }

  clear() {
    this.data = null;
    this.layer.replaceChildren();
    this.groups.clear();
    this.info.textContent = '';
    this.root = null;
    this.drawMinimap();
  }

  expandAll() {
    this.collapsed.clear();
    this.draw();
  }

  toggle(pointer) {
    if (this.collapsed.has(pointer)) this.collapsed.delete(pointer);
    else this.collapsed.add(pointer);
    this.draw();
  }

  draw() {
    if (!this.data) return;
    const started = performance.now();
    const root = hierarchy(this.data, (n) => (this.collapsed.has(n.pointer) ? null : n.children));
    root.each((d) => {
      d.label = shownLabel(labelOf(d.data));
      d.width = widthOf(d.label);
    });
    const unit = 10;
    tidyTree()
      .nodeSize([unit, ROW])
      .separation((a, b) => (a.width / 2 + b.width / 2 + GAP) / unit)(root);
    this.root = root;
    const edges = el('g', { class: 'edges' });
    const nodes = el('g', { class: 'nodes' });
    this.groups.clear();
    for (const d of root.descendants()) {
      if (d.parent) {
        const y0 = d.parent.y + HEIGHT;
        const ym = (y0 + d.y) / 2;
        el('path', { d: `M${d.parent.x},${y0} V${ym} H${d.x} V${d.y}`, 'data-to': d.data.pointer }, edges);
      }
      nodes.appendChild(this.nodeGroup(d));
    }
    this.layer.replaceChildren(edges, nodes);
    const shown = root.descendants().length;
    this.info.textContent = `${this.total} nodes` + (shown < this.total ? `, ${shown} shown` : '');
    this.applyMarks();
    this.svg.dataset.drawMs = (performance.now() - started).toFixed(1);  // layout and SVG, for the browser test
  }

  // The minimap: every drawn node as a dot, the view as a frame; clicking it moves the view
  // there. Shown when the tree does not fit the view.
  drawMinimap() {
    const m = this.minimap;
    m.replaceChildren();
    if (!this.root) {
      m.style.display = 'none';
      return;
    }
    const { minX, maxX, maxY } = this.extent();
    const f = Math.min(MINIMAP.width / (maxX - minX), MINIMAP.height / (maxY + 20));
    this.mini = { f, minX };
    m.setAttribute('width', Math.max(Math.ceil((maxX - minX) * f), 40));
    m.setAttribute('height', Math.max(Math.ceil((maxY + 20) * f), 24));
    for (const d of this.root.descendants()) {
      const cls = this.groups.get(d.data.pointer)?.getAttribute('class') || '';
      el('rect', { x: (d.x - d.width / 2 - minX) * f, y: d.y * f, width: Math.max(d.width * f, 1.5), height: Math.max(HEIGHT * f, 1.5),
                   class: cls.replace(/\bnode\b/, 'dot') }, m);
    }
    this.frame = el('rect', { class: 'frame' }, m);
    this.updateMinimap();
  }

  updateMinimap() {
    if (!this.root || !this.frame) return;
    const box = this.svg.getBoundingClientRect();
    const { x, y, k } = this.view;
    const { f, minX } = this.mini;
    const left = (-x / k - minX) * f;
    const top = (-y / k) * f;
    this.frame.setAttribute('x', left);
    this.frame.setAttribute('y', top);
    this.frame.setAttribute('width', (box.width / k) * f);
    this.frame.setAttribute('height', (box.height / k) * f);
    this.minimap.style.display = this.fitsInView() ? 'none' : '';
  }

  // Whether the whole drawn tree is inside the view as it is now.
  fitsInView() {
    const { minX, maxX, maxY } = this.extent();
    const box = this.svg.getBoundingClientRect();
    const { x, y, k } = this.view;
    return minX * k + x >= -1 && maxX * k + x <= box.width + 1 && y >= -1 && maxY * k + y <= box.height + 1;
  }

  minimapClick(ev) {
    const r = this.minimap.getBoundingClientRect();
    const { f, minX } = this.mini;
    this.centerOn((ev.clientX - r.left) / f + minX, (ev.clientY - r.top) / f);
  }

  // Moves the view so that the layout point (lx, ly) is at its centre, at the current scale.
  centerOn(lx, ly) {
    const box = this.svg.getBoundingClientRect();
    const k = this.view.k;
    this.view = { k, x: box.width / 2 - lx * k, y: box.height / 2 - ly * k };
    this.applyView();
  }

  // Draws `pointer` (expanding what hides it) and brings it to the view's centre, at a legible
  // scale at least.
  focus(pointer) {
    this.reveal(pointer);
    const d = this.root.descendants().find((n) => n.data.pointer === pointer);
    if (!d) return;
    if (this.view.k < LEGIBLE) this.view.k = 1;
    this.centerOn(d.x, d.y + HEIGHT / 2);
  }

  nodeGroup(d) {
    const n = d.data;
    const shape = shapeOf(n.type);
    const g = el('g', {
      class: `node shape-${shape} kind-${n.type}`,
      transform: `translate(${d.x},${d.y})`,
      'data-pointer': n.pointer,
      'data-kind': n.type,
    });
    el('title', {}, g).textContent = tooltipOf(n);
    outline(shape, d.width, g);
    const text = el('text', { x: 0, y: HEIGHT / 2 + 4, 'text-anchor': 'middle' }, g);
    text.textContent = d.label;
    const hidden = n.children && n.children.length && this.collapsed.has(n.pointer);
    if (n.children && n.children.length) {
      const t = el('g', { class: 'toggle', transform: `translate(0,${HEIGHT})` }, g);
      el('circle', { r: 7 }, t);
      el('text', { y: 4, 'text-anchor': 'middle' }, t).textContent = hidden ? '+' : '−';
      el('title', {}, t).textContent = hidden ? 'expand this subtree' : 'collapse this subtree';
      t.addEventListener('click', (ev) => {
        ev.stopPropagation();
        this.toggle(n.pointer);
      });
    }
    if (hidden) g.classList.add('collapsed');
    g.nodeData = n;
    this.groups.set(n.pointer, g);
    return g;
  }

  // marks: Map pointer -> {classes: [..], badge: text, note: text}; replaces the previous ones.
  setMarks(marks) {
    this.marks = marks;
    this.applyMarks();
  }

  applyMarks() {
    for (const g of this.groups.values()) {
      g.classList.remove('in-witness', 'current', 'success', 'failure', 'failing', 'finding', 'holds-mark', 'found');
      g.querySelectorAll('.badge').forEach((b) => b.remove());
    }
    for (const [pointer, m] of this.marks) {
      const g = this.visibleGroup(pointer);
      if (!g) continue;
      for (const c of m.classes || []) g.classList.add(c);
      if (m.badge) {
        const b = el('g', { class: 'badge', transform: `translate(0,-9)` }, g);
        const t = el('text', { 'text-anchor': 'middle' }, b);
        t.textContent = m.badge;
        if (m.note) el('title', {}, b).textContent = m.note;
      }
    }
    this.drawMinimap();
  }

  // The group of `pointer`, or of its nearest drawn ancestor when a collapsed subtree hides it.
  visibleGroup(pointer) {
    let p = pointer;
    while (p && !this.groups.has(p)) p = p.slice(0, p.lastIndexOf('/'));
    return this.groups.get(p);
  }

  // Expands the collapsed ancestors of `pointer`, so that it is drawn.
  reveal(pointer) {
    let changed = false;
    for (const p of [...this.collapsed]) {
      if (pointer.startsWith(p + '/')) {
        this.collapsed.delete(p);
        changed = true;
      }
    }
    if (changed) this.draw();
  }

  // Fits the tree to the view: folded first where it would not fit at a legible scale (a
  // root with more children than fit is panned instead).
  fit() {
    if (!this.root) return;
    this.foldToFit();
    const { minX, maxX, maxY } = this.extent();
    const box = this.svg.getBoundingClientRect();
    const k = Math.max(Math.min(box.width / (maxX - minX), box.height / (maxY + 20), 1.6), LEGIBLE) || 1;
    const wide = (maxX - minX) * k > box.width;
    this.view = { k, x: wide ? box.width / 2 - this.root.x * k : (box.width - (maxX - minX) * k) / 2 - minX * k, y: 20 };
    this.applyView();
  }

  // The drawing as a standalone SVG document: the whole tree (not the view), with the marks it
  // shows, each element's look inlined from the page's style sheet.
  standalone() {
    const PROPS = ['fill', 'stroke', 'stroke-width', 'stroke-dasharray', 'font-size', 'font-weight', 'font-family',
      'text-anchor', 'dominant-baseline', 'opacity'];
    const box = this.layer.getBBox();
    const pad = 16;
    const copy = this.layer.cloneNode(true);
    const from = [this.layer, ...this.layer.querySelectorAll('*')];
    const to = [copy, ...copy.querySelectorAll('*')];
    from.forEach((e, k) => {
      const style = getComputedStyle(e);
      to[k].setAttribute('style', PROPS.map((p) => `${p}:${style.getPropertyValue(p)}`).join(';'));
    });
    copy.setAttribute('transform', `translate(${pad - box.x},${pad - box.y})`);
    const out = document.createElementNS(NS, 'svg');
    const width = Math.ceil(box.width + 2 * pad);
    const height = Math.ceil(box.height + 2 * pad);
    for (const [k, v] of Object.entries({ xmlns: NS, width, height, viewBox: `0 0 ${width} ${height}` })) out.setAttribute(k, v);
    out.append(copy);
    return new XMLSerializer().serializeToString(out);
  }

  applyView() {
    const { x, y, k } = this.view;
    this.layer.setAttribute('transform', `translate(${x},${y}) scale(${k})`);
    this.updateMinimap();
  }

  listenPanZoom() {
    this.svg.addEventListener('wheel', (ev) => {
      ev.preventDefault();
      const box = this.svg.getBoundingClientRect();
      const px = ev.clientX - box.left;
      const py = ev.clientY - box.top;
      const f = Math.exp(-ev.deltaY * 0.0015);
      const k = Math.min(Math.max(this.view.k * f, 0.05), 6);
      const r = k / this.view.k;
      this.view = { k, x: px - (px - this.view.x) * r, y: py - (py - this.view.y) * r };
      this.applyView();
    }, { passive: false });
    let drag = null;
    this.svg.addEventListener('pointerdown', (ev) => {
      if (ev.target.closest('.toggle')) return;
      drag = { x: ev.clientX, y: ev.clientY, view: { ...this.view } };
      this.svg.setPointerCapture(ev.pointerId);
    });
    this.svg.addEventListener('pointermove', (ev) => {
      if (!drag) return;
      this.view = { ...drag.view, x: drag.view.x + ev.clientX - drag.x, y: drag.view.y + ev.clientY - drag.y };
      this.applyView();
    });
    // A press that did not move is a click on what lies under it (the capture hides the target).
    this.svg.addEventListener('pointerup', (ev) => {
      const still = drag && Math.abs(ev.clientX - drag.x) + Math.abs(ev.clientY - drag.y) < 4;
      drag = null;
      if (!still) return;
      const hit = document.elementFromPoint(ev.clientX, ev.clientY);
      const g = hit && hit.closest && hit.closest('#tree .node');
      if (g && g.nodeData) this.onPick(g.nodeData);
    });
    this.svg.addEventListener('pointercancel', () => { drag = null; });
  }
}
