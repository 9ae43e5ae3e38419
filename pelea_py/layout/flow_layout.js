// The one layout of a workflow diagram, run by the editor (in the browser) and by `pelea draw` (in an
// embedded V8): ELK's layered algorithm (elkjs) on nested groups. Both sides describe the diagram the
// same way and get the same picture back.
//
// A diagram: {boxes: [{id, w, h, group}], groups: [{id, parent, titleW}], arrows: [{id, source, target,
// labelW}], aspect?}. A box's `group` is the innermost island or enabling group holding it (null: none);
// a group's `parent` is the group holding it; aspect is the canvas's width / height (ASPECT when not
// given, as both sides leave it). Sizes are in the diagram's units (pixels at zoom 1).
//
// The answer: {boxes: {id: {x, y}} (centres), groups: {id: {x, y, w, h}} (top-left and size),
// arrows: {id: {points: [[x, y], ...], label: {x, y} (centre) | null}}}.
//
// Each level (the whole flow, or one group) reads left to right in one row or top to bottom in one
// column (phases below each other, as a session plan is read): whichever makes the whole picture read
// largest (see peleaFlowLayout). ELK's own wrapping into rows was tried and left out: it cuts even a
// small graph to reach the aspect ratio, and the arrows it cuts wind around the whole picture.
//
// Why a group is laid out on its own (ELK's SEPARATE_CHILDREN) with an arrow that leaves it split at a
// port on its border: the group is then one solid block for the level above, so groups never overlap,
// a box is inside a group's shading exactly when it belongs to it, and each level has its own direction
// (a graph flattened across groups, ELK's INCLUDE_CHILDREN, has one).

(function (root) {
  'use strict';

  const TITLE_H = 18;  // a group's title line, above what it holds
  const LABEL_H = 14;  // an arrow's label
  const MODES = ['row', 'column'];
  const ASPECT = 1.5;  // the editor's canvas in a 1600 x 1000 window
  // A self-loop (a while-loop's action, a greeting for each person) is drawn below its box, its label
  // below it: the box takes that much more room (ELK's own self-loops hug the box, a few pixels high).
  const LOOP_H = 52;  // and ELK's room between a label and its node

  function layoutOptions(aspect, top, mode) {
    return {
      'elk.algorithm': 'layered',
      'elk.direction': mode === 'column' ? 'DOWN' : 'RIGHT',
      'elk.aspectRatio': String(aspect),
      'elk.edgeRouting': 'ORTHOGONAL',
      'elk.spacing.nodeNode': '34',
      'elk.layered.spacing.nodeNodeBetweenLayers': mode === 'column' ? '22' : '36',
      'elk.spacing.edgeNode': '18',
      'elk.spacing.edgeEdge': '12',
      'elk.spacing.edgeLabel': '4',
      'elk.spacing.labelNode': '6',
      'elk.edgeLabels.placement': 'CENTER',
      'elk.layered.considerModelOrder.strategy': 'NODES_AND_EDGES',
      'elk.layered.crossingMinimization.forceNodeModelOrder': 'false',
      'elk.layered.nodePlacement.strategy': 'SIMPLE',
      'elk.layered.cycleBreaking.strategy': 'MODEL_ORDER',
      'elk.portConstraints': 'FREE',
      'elk.nodeLabels.placement': '[H_CENTER, V_TOP, INSIDE]',
      'elk.padding': top ? '[top=12,left=12,bottom=12,right=12]' : `[top=${TITLE_H + 12},left=14,bottom=14,right=14]`,
      'elk.json.shapeCoords': 'ROOT',
      'elk.json.edgeCoords': 'ROOT',
    };
  }

  // A box; one with a self-loop keeps room below it for the loop and its label, as a label of that size
  // outside the box (ELK leaves a node's outside labels clear, and its arrows still end on the box).
  function boxNode(b, loopW) {
    const node = {id: `box:${b.id}`, width: b.w, height: b.h};
    if (loopW === undefined) return node;
    return {...node, labels: [{text: 'self-loop', width: loopW, height: LOOP_H}],
      layoutOptions: {'elk.nodeLabels.placement': '[H_CENTER, V_BOTTOM, OUTSIDE]'}};
  }

  // The groups holding a box or group, innermost first.
  function chain(diagram, groupId) {
    const parents = Object.fromEntries(diagram.groups.map(g => [g.id, g.parent || null]));
    const out = [];
    for (let g = groupId || null; g; g = parents[g]) out.push(g);
    return out;
  }

  // modes: how each level ('' the whole flow, else a group's id) reads, when not in one row.
  function build(diagram, modes) {
    const aspect = diagram.aspect || ASPECT;
    const nodes = {'': {id: 'group:', layoutOptions: layoutOptions(aspect, true, modes[''] || 'row'), children: [],
      edges: []}};
    for (const g of diagram.groups) {
      nodes[g.id] = {id: `group:${g.id}`, layoutOptions: layoutOptions(aspect, false, modes[g.id] || 'row'),
        children: [], edges: [],
        ports: [], labels: [{text: g.id, width: g.titleW || 60, height: TITLE_H}]};
    }
    const looped = {};  // a box with a self-loop -> the room its label needs
    for (const a of diagram.arrows) if (a.source === a.target) looped[a.source] = Math.max(looped[a.source] || 0, (a.labelW || 0) + 8);
    // In reading order (ELK breaks cycles and orders layers by it): a box where the diagram lists it, a
    // group where its first box is.
    const first = {};
    diagram.boxes.forEach((b, i) => chain(diagram, b.group).forEach(g => { if (!(g in first)) first[g] = i; }));
    const placed = [...diagram.groups.map(g => [first[g.id] ?? diagram.boxes.length, 0, g.parent || '', nodes[g.id]]),
      ...diagram.boxes.map((b, i) => [i, 1, b.group || '', boxNode(b, looped[b.id])])];
    placed.sort((a, b) => a[0] - b[0] || a[1] - b[1]);
    for (const [, , parent, node] of placed) nodes[parent].children.push(node);
    const groupOf = Object.fromEntries(diagram.boxes.map(b => [b.id, b.group || null]));
    const hops = {};  // arrow id -> its ELK edges in order, and the one carrying its label
    diagram.arrows.forEach((a, index) => {
      if (a.source === a.target) return;
      const up = chain(diagram, groupOf[a.source]), down = chain(diagram, groupOf[a.target]);
      const common = up.find(g => down.includes(g)) || '';
      const climb = up.slice(0, common ? up.indexOf(common) : up.length);
      const descend = down.slice(0, common ? down.indexOf(common) : down.length).reverse();
      const ends = [`box:${a.source}`];
      const containers = [];
      for (const g of climb) {  // out of each group it leaves, through a port on the group's border
        const port = `port:${index}:out:${g}`;
        nodes[g].ports.push({id: port, width: 1, height: 1});
        containers.push(g);
        ends.push(port);
      }
      containers.push(common);
      for (const g of descend) {
        const port = `port:${index}:in:${g}`;
        nodes[g].ports.push({id: port, width: 1, height: 1});
        ends.push(port);
        containers.push(g);
      }
      ends.push(`box:${a.target}`);
      const ids = [];
      for (let i = 0; i + 1 < ends.length; i += 1) {
        const id = `edge:${index}:${i}`;
        const edge = {id, sources: [ends[i]], targets: [ends[i + 1]]};
        if (i === climb.length && a.labelW) edge.labels = [{text: a.id, width: a.labelW, height: LABEL_H}];
        nodes[containers[i]].edges.push(edge);
        ids.push(id);
      }
      hops[a.id] = {ids, labelled: ids[climb.length]};
    });
    for (const n of Object.values(nodes)) if (n.ports && !n.ports.length) delete n.ports;
    return {graph: nodes[''], hops};
  }

  function collect(node, out) {
    for (const c of node.children || []) {
      if (c.id.startsWith('box:')) {
        out.boxes[c.id.slice(4)] = {x: c.x + c.width / 2, y: c.y + c.height / 2};
      }
      else out.groups[c.id.slice(6)] = {x: c.x, y: c.y, w: c.width, h: c.height};
      collect(c, out);
    }
    for (const e of node.edges || []) out.edges[e.id] = e;
    return out;
  }

  function points(edge) {
    const out = [];
    for (const s of edge.sections || []) {
      out.push([s.startPoint.x, s.startPoint.y], ...(s.bendPoints || []).map(p => [p.x, p.y]),
        [s.endPoint.x, s.endPoint.y]);
    }
    return out;
  }

  function answer(diagram, laid, hops) {
    const found = collect(laid, {boxes: {}, groups: {}, edges: {}});
    const arrows = {};
    const heights = Object.fromEntries(diagram.boxes.map(b => [b.id, b.h]));
    for (const a of diagram.arrows.filter(x => x.source === x.target)) {
      const {x, y} = found.boxes[a.source], bottom = y + heights[a.source] / 2;
      arrows[a.id] = {points: [[x - 15, bottom], [x - 25, bottom + 36], [x + 25, bottom + 36], [x + 15, bottom]],
        label: {x, y: bottom + 48}};
    }
    for (const [id, {ids, labelled}] of Object.entries(hops)) {
      const line = [];
      for (const hop of ids) {
        for (const p of points(found.edges[hop] || {})) {
          const last = line[line.length - 1];
          if (!last || Math.abs(last[0] - p[0]) > 0.01 || Math.abs(last[1] - p[1]) > 0.01) line.push(p);
        }
      }
      const label = ((found.edges[labelled] || {}).labels || [])[0];
      arrows[id] = {points: line, label: label && label.x !== undefined
        ? {x: label.x + label.width / 2, y: label.y + label.height / 2} : null};
    }
    return {boxes: found.boxes, groups: found.groups, arrows};
  }

  // The ways of reading are tried level by level, the whole flow first, once each, for the picture
  // that reads largest when fitted to a canvas of the diagram's aspect ratio (the one that is smallest
  // there): a change is kept only when it gains more than 2%, so a diagram that fits as one row stays
  // one row. One sweep (1 + one run of ELK per level) is what a redraw can afford.
  // A model still being written may name a state or an island twice (the checks say so): the first is
  // drawn, as the editor's canvas does, and an arrow to a box that is not there is left out.
  function once(diagram) {
    const unique = list => list.filter((x, i) => list.findIndex(y => y.id === x.id) === i);
    const groupIds = new Set(diagram.groups.map(g => g.id));
    const inKnown = g => (g && groupIds.has(g) ? g : null);
    const groups = unique(diagram.groups).map(g => ({...g, parent: inKnown(g.parent)}));
    const boxes = unique(diagram.boxes).map(b => ({...b, group: inKnown(b.group)}));
    const known = new Set(boxes.map(b => b.id));
    const arrows = unique(diagram.arrows).filter(a => known.has(a.source) && known.has(a.target));
    return {...diagram, boxes, groups, arrows};
  }

  root.peleaFlowLayout = async function (ELKClass, given) {
    const diagram = once(given), elk = new ELKClass(), aspect = diagram.aspect || ASPECT;
    const run = async modes => {
      const built = build(diagram, modes);
      const laid = await elk.layout(built.graph);
      return {built, laid, cost: Math.max(laid.width / aspect, laid.height)};
    };
    let modes = {}, best = await run(modes);
    for (const level of ['', ...diagram.groups.map(g => g.id)]) {
      for (const mode of MODES.slice(1)) {
        const tried = {...modes, [level]: mode}, result = await run(tried);
        if (result.cost < best.cost * 0.98) ({tried: modes, result: best} = {tried, result});
      }
    }
    return answer(diagram, best.laid, best.built.hops);
  };

})(typeof window !== 'undefined' ? window : this);
