// wsm report: the best behaviour of a cell in motion. Hand-written, no library: a 2D
// <canvas> with a perspective projection and a painter's-algorithm depth sort. The data
// (script#wsm-motion-data) holds one or more runs (two side by side in a comparison), each
// with its scene and, per cell, its frames: every segment's and the tool's world pose and
// every segment's effort as int16 frame-to-frame differences per channel, gzip, base64.
(function () {
  'use strict';
  var el = document.getElementById('wsm-motion-data');
  var root = document.getElementById('motion-player');
  if (!el || !root) return;
  var cfg = JSON.parse(el.textContent);
  var SERIES = [
    { i: 0, title: 'back flexion [deg]' },
    { i: 1, title: 'CoM margin to the front of the support [m]' },
    { i: 2, title: 'lumbar flexion torque / capacity' },
    { i: 3, title: 'REBA score' }
  ];
  var RUN_COLORS = ['#1f5fd7', '#e6550d'];
  var HOME = { yaw: -2.05, pitch: 0.32, dist: 3.4 };

  // ---- small vector helpers ----
  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function add(a, b) { return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
  function scale(a, s) { return [a[0] * s, a[1] * s, a[2] * s]; }
  function norm(a) { var n = Math.sqrt(dot(a, a)) || 1; return scale(a, 1 / n); }
  // Rotate v by the unit quaternion q = [x, y, z, w].
  function rot(q, v) {
    var u = [q[0], q[1], q[2]], w = q[3];
    var t = scale(cross(u, v), 2);
    return add(add(v, scale(t, w)), cross(u, t));
  }
  function qmul(a, b) {
    return [a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
      a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
      a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
      a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2]];
  }
  // Pose = {p, q}; compose a * (local pose [x y z qx qy qz qw]).
  function compose(a, l) {
    return { p: add(a.p, rot(a.q, [l[0], l[1], l[2]])), q: qmul(a.q, [l[3], l[4], l[5], l[6]]) };
  }
  function apply(a, v) { return add(a.p, rot(a.q, v)); }
  function effortColor(e, light) {
    var x = Math.max(0, Math.min(1, e));
    var hue = 120 * (1 - x);
    return 'hsl(' + hue.toFixed(0) + ',70%,' + (38 + 22 * light).toFixed(0) + '%)';
  }
  function shade(base, light) { // base = [r, g, b] in 0-255
    var k = 0.55 + 0.45 * light;
    return 'rgb(' + base.map(function (c) { return Math.round(c * k); }).join(',') + ')';
  }

  // ---- decoding of a cell's frames ----
  function decode(cell) {
    if (cell.ch) return Promise.resolve(cell);
    var bin = atob(cell.frames), u8 = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; i++) u8[i] = bin.charCodeAt(i);
    var stream = new Blob([u8]).stream().pipeThrough(new DecompressionStream('gzip'));
    return new Response(stream).arrayBuffer().then(function (buf) {
      var raw = new Int16Array(buf), n = cell.n, out = new Float32Array(raw.length);
      for (var c = 0; c < raw.length / n; c++) {
        var acc = 0;
        for (var k = 0; k < n; k++) { acc = ((acc + raw[c * n + k]) << 16) >> 16; out[c * n + k] = acc; }
      }
      cell.ch = out;
      cell.nb = cell.bodies.length;
      return cell;
    });
  }
  function poseAt(cell, i, k) {
    var n = cell.n, c = cell.ch, b = 7 * i * n + k;
    var q = [c[b + 3 * n], c[b + 4 * n], c[b + 5 * n], c[b + 6 * n]];
    var m = Math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) || 1;
    return { p: [c[b] / 1e4, c[b + n] / 1e4, c[b + 2 * n] / 1e4], q: q.map(function (x) { return x / m; }) };
  }
  function effortAt(cell, i, k) { return cell.ch[(7 * (cell.nb + 1) + i) * cell.n + k] / 1000; }
  function tipAt(run, cell, k) { return apply(poseAt(cell, cell.nb, k), run.scene.tip_offset); }

  // ---- the player: one clock for every view ----
  var player = {
    t: 0, playing: false, speed: 1, duration: 0, index: null, frame: 0, frames: 0,
    ticks: 0, cursorT: null, cam: { yaw: HOME.yaw, pitch: HOME.pitch, dist: HOME.dist }, views: []
  };
  window.wsmMotion = player;

  function h(tag, attrs, text) {
    var e = document.createElement(tag);
    Object.keys(attrs || {}).forEach(function (k) { e.setAttribute(k, attrs[k]); });
    if (text !== undefined) e.textContent = text;
    return e;
  }
  var viewsBox = h('div', { class: 'motion-views' });
  var width = cfg.runs.length > 1 ? 540 : 760;
  cfg.runs.forEach(function (run, r) {
    var box = h('div', { class: 'motion-view' });
    var label = h('div', { class: 'motion-label' }, run.label || '');
    var canvas = h('canvas', { class: 'motion-canvas', width: width, height: 480, 'data-run': r });
    var errs = h('div', { class: 'motion-errors muted' });
    box.append(label, canvas, errs);
    viewsBox.append(box);
    player.views.push({ run: run.data, label: run.label || '', canvas: canvas, ctx: canvas.getContext('2d'),
      labelEl: label, errEl: errs, cell: null, color: RUN_COLORS[r % 2] });
  });
  var controls = h('div', { class: 'motion-controls' });
  var play = h('button', { id: 'motion-play', type: 'button' }, '▶ play');
  var scrub = h('input', { id: 'motion-scrub', type: 'range', min: 0, max: 1000, value: 0, step: 1 });
  var speed = h('select', { id: 'motion-speed' });
  [0.25, 0.5, 1, 2, 4].forEach(function (s) {
    var o = h('option', { value: s }, s + '×'); if (s === 1) o.selected = true; speed.append(o);
  });
  var presets = ['reset', 'side', 'top'].map(function (p) {
    return h('button', { type: 'button', 'data-preset': p }, p);
  });
  var frameEl = h('span', { id: 'motion-frame' }, 'frame – / –');
  var timeEl = h('span', { id: 'motion-time' }, '');
  var phaseEl = h('span', { id: 'motion-phase' }, '');
  controls.append(play, scrub, h('label', {}, ' speed '), speed);
  presets.forEach(function (b) { controls.append(b); });
  controls.append(frameEl, timeEl, phaseEl);
  var seriesCanvas = h('canvas', { id: 'motion-series', width: 1100, height: 190 });
  var hint = h('p', { class: 'muted', id: 'motion-hint' },
    'Click a cell of the map to play its best behaviour. Drag to orbit, wheel to zoom.');
  root.append(hint, viewsBox, controls, seriesCanvas);

  function phaseAt(scene, t) {
    for (var i = 0; i < scene.phases.length; i++) {
      var p = scene.phases[i];
      if (t >= p[1] && t < p[2]) return p[0];
    }
    return 'done';
  }
  function frameOf(cell, t) {
    return Math.max(0, Math.min(cell.n - 1, Math.round((t - cell.t0) / cell.dt)));
  }

  // ---- camera and projection ----
  function camera(view) {
    var c = player.cam, W = view.canvas.width, H = view.canvas.height;
    var cp = Math.cos(c.pitch), sp = Math.sin(c.pitch);
    var eye = add(view.target, [c.dist * cp * Math.cos(c.yaw), c.dist * cp * Math.sin(c.yaw), c.dist * sp]);
    var f = norm(sub(view.target, eye)), r = norm(cross(f, [0, 0, 1])), u = cross(r, f);
    return { eye: eye, f: f, r: r, u: u, W: W, H: H, focal: 1.25 * H };
  }
  function proj(c, p) {
    var d = sub(p, c.eye), z = Math.max(0.05, dot(d, c.f));
    return [c.W / 2 + c.focal * dot(d, c.r) / z, c.H / 2 - c.focal * dot(d, c.u) / z, z];
  }
  var LIGHT = norm([0.4, -0.5, 0.8]);
  var FACES = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]];
  function boxPrims(c, prims, center, he, q, fill, alpha) {
    var corners = [];
    for (var i = 0; i < 8; i++) {
      var l = [(i & 4 ? 1 : -1) * he[0], (i & 2 ? 1 : -1) * he[1], (i & 1 ? 1 : -1) * he[2]];
      corners.push(add(center, rot(q, l)));
    }
    FACES.forEach(function (f) {
      var w = f.map(function (i) { return corners[i]; });
      var n = norm(cross(sub(w[1], w[0]), sub(w[3], w[0])));
      var mid = scale(add(add(w[0], w[1]), add(w[2], w[3])), 0.25);
      if (dot(n, sub(mid, c.eye)) > 0) n = scale(n, -1);
      var pts = w.map(function (p) { return proj(c, p); });
      var z = (pts[0][2] + pts[1][2] + pts[2][2] + pts[3][2]) / 4;
      var light = Math.abs(dot(n, LIGHT));
      prims.push({ z: z, kind: 'poly', pts: pts, fill: typeof fill === 'function' ? fill(light) : shade(fill, light), alpha: alpha || 1 });
    });
  }
  function capsulePrim(c, prims, a, b, r, color) {
    var pa = proj(c, a), pb = proj(c, b), z = (pa[2] + pb[2]) / 2;
    prims.push({ z: z, kind: 'capsule', a: pa, b: pb, w: Math.max(1.5, 2 * r * c.focal / z), color: color });
  }
  function spherePrim(c, prims, p, r, color) {
    var s = proj(c, p);
    prims.push({ z: s[2], kind: 'circle', c: s, r: Math.max(1.5, r * c.focal / s[2]), color: color });
  }
  var BOX_COLORS = { conveyor: [170, 170, 175], panel: [140, 109, 79], tool_holder: [159, 182, 205] };

  function drawView(view) {
    var ctx = view.ctx, W = view.canvas.width, H = view.canvas.height;
    ctx.fillStyle = '#f7f7f4'; ctx.fillRect(0, 0, W, H);
    var cell = view.cell, run = view.run, scene = run.scene;
    if (!view.target) view.target = [0.45, 0, 0.85];
    var c = camera(view);
    // Ground grid and the feet area (under everything).
    ctx.strokeStyle = '#ddd'; ctx.lineWidth = 1;
    for (var g = -1; g <= 1.0001; g += 0.25) {
      var a1 = proj(c, [-0.75, g, 0]), b1 = proj(c, [2.0, g, 0]);
      var a2 = proj(c, [g + 0.5, -1, 0]), b2 = proj(c, [g + 0.5, 1, 0]);
      ctx.beginPath(); ctx.moveTo(a1[0], a1[1]); ctx.lineTo(b1[0], b1[1]);
      ctx.moveTo(a2[0], a2[1]); ctx.lineTo(b2[0], b2[1]); ctx.stroke();
    }
    var f = scene.feet, fa = [[f[0], f[2], 0], [f[1], f[2], 0], [f[1], f[3], 0], [f[0], f[3], 0]].map(function (p) { return proj(c, p); });
    ctx.fillStyle = 'rgba(106,159,106,0.25)'; ctx.strokeStyle = '#6a9f6a'; ctx.setLineDash([5, 3]);
    ctx.beginPath(); fa.forEach(function (p, i) { if (i) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]); });
    ctx.closePath(); ctx.fill(); ctx.stroke(); ctx.setLineDash([]);
    var prims = [];
    scene.boxes.forEach(function (b) {
      boxPrims(c, prims, b.c, b.h, [0, 0, 0, 1], BOX_COLORS[b.name] || [150, 150, 150], b.name === 'panel' ? 0.85 : 1);
    });
    scene.holes.forEach(function (hole) { spherePrim(c, prims, hole.p, 0.008, '#d7301f'); });
    var k = 0;
    if (cell && cell.ch) {
      k = frameOf(cell, player.t);
      cell.bodies.forEach(function (body, i) {
        var pose = poseAt(cell, i, k), e = effortAt(cell, i, k);
        body.shapes.forEach(function (s) {
          var pl = s[s.length - 1], sp = compose(pose, pl);
          if (s[0] === 'capsule') {
            capsulePrim(c, prims, apply(sp, [0, 0, -s[2]]), apply(sp, [0, 0, s[2]]), s[1], effortColor(e, 0.5));
          } else if (s[0] === 'box') {
            boxPrims(c, prims, sp.p, [s[1], s[2], s[3]], sp.q, function (light) { return effortColor(e, light); });
          } else {
            spherePrim(c, prims, sp.p, s[1], effortColor(e, 0.6));
          }
        });
      });
      var tool = poseAt(cell, cell.nb, k);
      capsulePrim(c, prims, tool.p, apply(tool, scene.tip_offset), scene.tool_radius, '#1f5fd7');
    }
    prims.sort(function (a, b) { return b.z - a.z; });
    prims.forEach(function (p) {
      if (p.kind === 'poly') {
        ctx.globalAlpha = p.alpha; ctx.fillStyle = p.fill; ctx.strokeStyle = 'rgba(0,0,0,0.25)'; ctx.lineWidth = 0.7;
        ctx.beginPath(); p.pts.forEach(function (q, i) { if (i) ctx.lineTo(q[0], q[1]); else ctx.moveTo(q[0], q[1]); });
        ctx.closePath(); ctx.fill(); ctx.stroke(); ctx.globalAlpha = 1;
      } else if (p.kind === 'capsule') {
        ctx.lineCap = 'round';
        ctx.strokeStyle = 'rgba(0,0,0,0.45)'; ctx.lineWidth = p.w + 1.5;
        ctx.beginPath(); ctx.moveTo(p.a[0], p.a[1]); ctx.lineTo(p.b[0], p.b[1]); ctx.stroke();
        ctx.strokeStyle = p.color; ctx.lineWidth = p.w;
        ctx.beginPath(); ctx.moveTo(p.a[0], p.a[1]); ctx.lineTo(p.b[0], p.b[1]); ctx.stroke();
      } else {
        ctx.fillStyle = p.color; ctx.strokeStyle = 'rgba(0,0,0,0.45)'; ctx.lineWidth = 1;
        ctx.beginPath(); ctx.arc(p.c[0], p.c[1], p.r, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
      }
    });
    if (cell && cell.ch) {
      // The tool tip's path (whole behaviour light, up to now dark) and its error at each hole.
      ctx.lineWidth = 1.2;
      [[cell.n - 1, 'rgba(31,95,215,0.25)'], [k, 'rgba(31,95,215,0.9)']].forEach(function (pass) {
        ctx.strokeStyle = pass[1]; ctx.beginPath();
        for (var j = 0; j <= pass[0]; j++) {
          var s = proj(c, tipAt(run, cell, j));
          if (j) ctx.lineTo(s[0], s[1]); else ctx.moveTo(s[0], s[1]);
        }
        ctx.stroke();
      });
      ctx.font = '11px system-ui, sans-serif';
      scene.holes.forEach(function (hole, i) {
        var e = cell.hole_errors_m[i], s = proj(c, hole.p);
        var ok = e !== null && e <= scene.tolerance_m;
        ctx.fillStyle = e === null ? '#777' : (ok ? '#1b7a33' : '#b2182b');
        ctx.fillText('hole ' + (i + 1) + ': ' + (e === null ? 'not reached' : (1000 * e).toFixed(1) + ' mm'), s[0] + 6, s[1] - 4);
      });
      ctx.fillStyle = '#333'; ctx.font = '12px system-ui, sans-serif';
      ctx.fillText(phaseAt(scene, player.t) + '   t = ' + player.t.toFixed(2) + ' s   frame ' + (k + 1) + ' / ' + cell.n, 8, H - 10);
    } else {
      ctx.fillStyle = '#666'; ctx.font = '13px system-ui, sans-serif';
      ctx.fillText(view.message || 'Click a cell of the map.', 12, 22);
    }
    // Effort legend.
    for (var x = 0; x < 100; x++) { ctx.fillStyle = effortColor(x / 99, 0.5); ctx.fillRect(W - 120 + x, 10, 1, 10); }
    ctx.fillStyle = '#333'; ctx.font = '10px system-ui, sans-serif';
    ctx.fillText('|τ|/τmax 0', W - 160, 19); ctx.fillText('1', W - 16, 19);
  }

  function drawSeries() {
    var ctx = seriesCanvas.getContext('2d'), W = seriesCanvas.width, H = seriesCanvas.height;
    ctx.clearRect(0, 0, W, H);
    var pw = W / SERIES.length, top = 18, bottom = H - 20;
    var tmax = Math.max(player.duration, 1e-3);
    SERIES.forEach(function (spec, j) {
      var x0 = j * pw + 34, x1 = (j + 1) * pw - 8;
      var lo = Infinity, hi = -Infinity;
      player.views.forEach(function (v) {
        if (!v.cell) return;
        v.cell.series[spec.i].forEach(function (y) { if (y !== null) { lo = Math.min(lo, y); hi = Math.max(hi, y); } });
      });
      if (!isFinite(lo)) { lo = 0; hi = 1; }
      if (hi - lo < 1e-9) { hi = lo + 1; }
      var X = function (t) { return x0 + (x1 - x0) * t / tmax; };
      var Y = function (y) { return bottom - (bottom - top) * (y - lo) / (hi - lo); };
      ctx.strokeStyle = '#999'; ctx.lineWidth = 1; ctx.strokeRect(x0, top, x1 - x0, bottom - top);
      ctx.fillStyle = '#333'; ctx.font = '11px system-ui, sans-serif';
      ctx.fillText(spec.title, x0, top - 5);
      ctx.font = '10px system-ui, sans-serif';
      ctx.fillText(String(Math.round(hi * 100) / 100), j * pw + 2, top + 8);
      ctx.fillText(String(Math.round(lo * 100) / 100), j * pw + 2, bottom);
      ctx.fillText('0', x0, bottom + 12); ctx.fillText(tmax.toFixed(1) + ' s', x1 - 26, bottom + 12);
      var scene = player.views[0].run.scene;
      ctx.strokeStyle = '#eee';
      scene.phases.forEach(function (p) { ctx.beginPath(); ctx.moveTo(X(p[1]), top); ctx.lineTo(X(p[1]), bottom); ctx.stroke(); });
      player.views.forEach(function (v) {
        if (!v.cell) return;
        var ys = v.cell.series[spec.i];
        ctx.strokeStyle = v.color; ctx.lineWidth = 1.4; ctx.beginPath();
        var started = false;
        ys.forEach(function (y, k) {
          if (y === null) { started = false; return; }
          var px = X(v.cell.t0 + k * v.cell.dt), py = Y(y);
          if (started) ctx.lineTo(px, py); else { ctx.moveTo(px, py); started = true; }
        });
        ctx.stroke();
      });
      if (player.index !== null) {
        ctx.strokeStyle = '#d7301f'; ctx.lineWidth = 1.5;
        ctx.beginPath(); ctx.moveTo(X(player.t), top); ctx.lineTo(X(player.t), bottom); ctx.stroke();
      }
    });
    player.cursorT = player.index === null ? null : player.t;
    seriesCanvas.setAttribute('data-cursor-t', player.cursorT === null ? '' : player.t.toFixed(3));
  }

  function render() {
    player.views.forEach(drawView);
    drawSeries();
    var v0 = player.views.filter(function (v) { return v.cell; })[0];
    if (v0) {
      player.frame = frameOf(v0.cell, player.t); player.frames = v0.cell.n;
      frameEl.textContent = 'frame ' + (player.frame + 1) + ' / ' + player.frames;
      timeEl.textContent = 't = ' + player.t.toFixed(2) + ' s';
      phaseEl.textContent = 'phase: ' + phaseAt(v0.run.scene, player.t);
      scrub.value = String(Math.round(1000 * player.t / Math.max(player.duration, 1e-3)));
    }
  }

  var last = null;
  function tick(now) {
    if (player.playing && last !== null) {
      player.t += (now - last) / 1000 * player.speed;
      if (player.t > player.duration) player.t = 0;
      player.ticks++;
    }
    last = now;
    render();
    if (player.playing) requestAnimationFrame(tick); else last = null;
  }
  function setPlaying(on) {
    if (on === player.playing) return;
    player.playing = on && player.index !== null;
    play.textContent = player.playing ? '❚❚ pause' : '▶ play';
    if (player.playing) requestAnimationFrame(tick);
  }

  function load(index) {
    var jobs = player.views.map(function (v) {
      var cell = v.run.cells[String(index)];
      v.cell = null;
      v.labelEl.textContent = [v.label, cell ? cell.label : ''].filter(Boolean).join(' — ');
      v.message = cell ? 'loading…' : 'No motion kept for this cell (not evaluated, or the archive changed since).';
      v.errEl.textContent = '';
      if (!cell) return Promise.resolve();
      return decode(cell).then(function (c) {
        v.cell = c;
        var pel = poseAt(c, 0, 0).p, boxes = v.run.scene.boxes;
        var bx = boxes.length ? boxes.reduce(function (s, b) { return s + b.c[0]; }, 0) / boxes.length : pel[0] + 0.5;
        v.target = [(pel[0] + bx) / 2, pel[1], 0.85];
        v.errEl.textContent = 'Tool tip to each hole, mean over its hold: ' + c.hole_errors_m.map(function (e, i) {
          return 'hole ' + (i + 1) + ' ' + (e === null ? 'not reached' : (1000 * e).toFixed(1) + ' mm');
        }).join(', ') + ' (C_perf ' + (1000 * v.run.scene.tolerance_m).toFixed(0) + ' mm).';
      });
    });
    player.index = index;
    return Promise.all(jobs).then(function () {
      player.duration = 0;
      player.views.forEach(function (v) {
        if (v.cell) player.duration = Math.max(player.duration, v.cell.t0 + (v.cell.n - 1) * v.cell.dt);
      });
      player.t = 0;
      if (player.views.some(function (v) { return v.cell; })) {
        hint.textContent = 'Playing cell ' + index + '. Drag to orbit, wheel to zoom.';
        setPlaying(true);
      } else {
        setPlaying(false);
      }
      render();
    }).catch(function (e) { hint.textContent = 'Cannot decode the motion: ' + e; });
  }
  player.load = load;

  // ---- controls ----
  play.addEventListener('click', function () { setPlaying(!player.playing); });
  scrub.addEventListener('input', function () {
    setPlaying(false);
    player.t = player.duration * Number(scrub.value) / 1000;
    render();
  });
  speed.addEventListener('change', function () { player.speed = Number(speed.value); });
  presets.forEach(function (b) {
    b.addEventListener('click', function () {
      var p = b.getAttribute('data-preset');
      if (p === 'side') { player.cam.yaw = -Math.PI / 2; player.cam.pitch = 0.05; }
      else if (p === 'top') { player.cam.yaw = -Math.PI / 2; player.cam.pitch = 1.5; }
      else { player.cam.yaw = HOME.yaw; player.cam.pitch = HOME.pitch; player.cam.dist = HOME.dist; }
      render();
    });
  });
  player.views.forEach(function (v) {
    var drag = null;
    v.canvas.addEventListener('mousedown', function (e) { drag = [e.clientX, e.clientY]; e.preventDefault(); });
    window.addEventListener('mouseup', function () { drag = null; });
    window.addEventListener('mousemove', function (e) {
      if (!drag) return;
      player.cam.yaw -= (e.clientX - drag[0]) * 0.01;
      player.cam.pitch = Math.max(-0.3, Math.min(1.5, player.cam.pitch + (e.clientY - drag[1]) * 0.01));
      drag = [e.clientX, e.clientY];
      if (!player.playing) render();
    });
    v.canvas.addEventListener('wheel', function (e) {
      e.preventDefault();
      player.cam.dist = Math.max(0.8, Math.min(12, player.cam.dist * Math.exp(e.deltaY * 0.001)));
      if (!player.playing) render();
    }, { passive: false });
  });
  document.querySelectorAll('.cell').forEach(function (cellEl) {
    cellEl.addEventListener('click', function () { load(Number(cellEl.getAttribute('data-index'))); });
  });
  render();
})();
