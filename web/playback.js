/* nmsgait 3-D playback: plays playback.json (stick-figure points per frame, from the model's
 * kinematics, written by `nmsgait report`) with three.js and orbit controls written here.
 * A classic script (no modules), so that the page also runs from file://, where the data
 * come from playback_data.js instead of fetch().  Without WebGL (or three.js) it falls back
 * to a 2-D canvas with the same camera.  document.title reports the frame shown:
 *   "nmsgait playback: frame F of N, advanced A (renderer, source)". */
(function () {
  'use strict';

  var SIDE_COLOR = [0x202020, 0xb31010, 0x2040c0];
  var SIDE_CSS = ['#202020', '#b31010', '#2040c0'];
  var view = document.getElementById('view');
  var el = function (id) { return document.getElementById(id); };

  var S = {
    data: null, n: 0, np: 0, frame: 0, advanced: 0, clock: 0, playing: true, speed: 1,
    follow: true, source: '', renderer: 'none', last: null,
    /* camera: spherical coordinates about a target, Z up */
    az: -Math.PI / 2, el: 0.25, dist: 4.0, target: [0, 0, 0.9], pan: [0, 0, 0]
  };

  function setTitle() {
    document.title = 'nmsgait playback: frame ' + S.frame + ' of ' + S.n + ', advanced ' + S.advanced +
      ' (' + S.renderer + ', ' + S.source + ')';
    document.body.setAttribute('data-frame', String(S.frame));
    document.body.setAttribute('data-advanced', String(S.advanced));
  }

  function message(s) { el('msg').textContent = s || ''; }

  /* ------------------------------------------------------------------ data */
  function load() {
    function embedded(why) {
      if (window.NMS_PLAYBACK) { start(window.NMS_PLAYBACK, 'embedded'); return; }
      var s = document.createElement('script');
      s.src = 'playback_data.js';
      s.onload = function () {
        if (window.NMS_PLAYBACK) start(window.NMS_PLAYBACK, 'embedded');
        else fail('playback_data.js did not define the data');
      };
      s.onerror = function () { fail('cannot load playback.json (' + why + ') or playback_data.js'); };
      document.head.appendChild(s);
    }
    if (location.protocol === 'file:' || typeof fetch !== 'function') { embedded('file system'); return; }
    fetch('playback.json').then(function (r) {
      if (!r.ok) throw new Error('HTTP ' + r.status);
      return r.json();
    }).then(function (d) { start(d, 'json'); }, function (e) { embedded(String(e)); });
  }

  function fail(s) {
    message(s);
    S.source = 'failed';
    setTitle();
  }

  function point(f, p) {
    var a = S.data.frames[f], k = 3 * p;
    return [a[k] || 0, a[k + 1] || 0, a[k + 2] || 0];
  }

  /* ------------------------------------------------------------------ camera */
  function eye() {
    var t = [S.target[0] + S.pan[0], S.target[1] + S.pan[1], S.target[2] + S.pan[2]];
    var ce = Math.cos(S.el);
    return {
      eye: [t[0] + S.dist * ce * Math.cos(S.az), t[1] + S.dist * ce * Math.sin(S.az), t[2] + S.dist * Math.sin(S.el)],
      target: t
    };
  }

  function setView(v) {
    if (v === 'side') { S.az = -Math.PI / 2; S.el = 0.05; }
    else if (v === 'front') { S.az = 0; S.el = 0.05; }
    else if (v === 'top') { S.az = -Math.PI / 2; S.el = 1.52; }
    else { S.az = -Math.PI / 4; S.el = 0.35; }
    S.pan = [0, 0, 0];
  }

  function controls(canvas) {
    var drag = null, pinch = null;
    canvas.addEventListener('contextmenu', function (e) { e.preventDefault(); });
    canvas.addEventListener('pointerdown', function (e) {
      canvas.setPointerCapture(e.pointerId);
      drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey, id: e.pointerId };
    });
    canvas.addEventListener('pointermove', function (e) {
      if (!drag || pinch) return;
      var dx = e.clientX - drag.x, dy = e.clientY - drag.y;
      drag.x = e.clientX; drag.y = e.clientY;
      if (drag.pan) {
        var k = S.dist / Math.max(200, canvas.clientHeight);
        var rx = -Math.sin(S.az), ry = Math.cos(S.az);   /* screen right in the ground plane */
        S.pan[0] -= k * dx * rx; S.pan[1] -= k * dx * ry;
        S.pan[2] += k * dy;
      } else {
        S.az -= dx * 0.008;
        S.el = Math.max(-1.5, Math.min(1.55, S.el + dy * 0.008));
      }
    });
    canvas.addEventListener('pointerup', function () { drag = null; });
    canvas.addEventListener('pointercancel', function () { drag = null; });
    canvas.addEventListener('wheel', function (e) {
      e.preventDefault();
      S.dist = Math.max(0.5, Math.min(60, S.dist * Math.exp(e.deltaY * 0.001)));
    }, { passive: false });
    canvas.addEventListener('touchstart', function (e) {
      if (e.touches.length === 2) {
        pinch = Math.hypot(e.touches[0].clientX - e.touches[1].clientX, e.touches[0].clientY - e.touches[1].clientY);
      }
    }, { passive: true });
    canvas.addEventListener('touchmove', function (e) {
      if (pinch && e.touches.length === 2) {
        var d = Math.hypot(e.touches[0].clientX - e.touches[1].clientX, e.touches[0].clientY - e.touches[1].clientY);
        if (d > 0) S.dist = Math.max(0.5, Math.min(60, S.dist * pinch / d));
        pinch = d;
      }
    }, { passive: true });
    canvas.addEventListener('touchend', function (e) { if (e.touches.length < 2) pinch = null; });
  }

  /* ------------------------------------------------------------------ three.js renderer */
  function makeThree() {
    if (typeof THREE === 'undefined') throw new Error('three.js not loaded');
    var renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(view.clientWidth, view.clientHeight);
    view.appendChild(renderer.domElement);
    var scene = new THREE.Scene();
    scene.background = new THREE.Color(0xe9eef3);
    var camera = new THREE.PerspectiveCamera(40, view.clientWidth / Math.max(1, view.clientHeight), 0.05, 500);
    camera.up.set(0, 0, 1);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
    var sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(3, -5, 8);
    scene.add(sun);

    /* ground: the extent of the walk */
    var xs = [Infinity, -Infinity], ys = [Infinity, -Infinity];
    for (var f = 0; f < S.n; f++) {
      var p = point(f, 0);
      xs[0] = Math.min(xs[0], p[0]); xs[1] = Math.max(xs[1], p[0]);
      ys[0] = Math.min(ys[0], p[1]); ys[1] = Math.max(ys[1], p[1]);
    }
    if (!isFinite(xs[0])) { xs = [0, 0]; ys = [0, 0]; }
    var size = Math.ceil(Math.max(xs[1] - xs[0], ys[1] - ys[0]) + 6);
    /* the grid as 0.5 m pieces: a line with an end behind the camera is dropped by some
     * software renderers, a short piece only near the camera */
    var cx = 0.5 * (xs[0] + xs[1]), cy = 0.5 * (ys[0] + ys[1]), h = 0.5 * size, gv = [];
    for (var gi = -h; gi <= h + 1e-9; gi += 0.5)
      for (var gj = -h; gj < h - 1e-9; gj += 0.5) {
        gv.push(cx + gi, cy + gj, 0, cx + gi, cy + gj + 0.5, 0);
        gv.push(cx + gj, cy + gi, 0, cx + gj + 0.5, cy + gi, 0);
      }
    var gg = new THREE.BufferGeometry();
    gg.setAttribute('position', new THREE.Float32BufferAttribute(gv, 3));
    var grid = new THREE.LineSegments(gg, new THREE.LineBasicMaterial({ color: 0x9aa6b4 }));
    grid.position.set(0, 0, 0);
    scene.add(grid);
    var floor = new THREE.Mesh(new THREE.PlaneGeometry(size, size),
      new THREE.MeshLambertMaterial({ color: 0xffffff }));
    floor.position.set(cx, cy, -0.01);
    scene.add(floor);
    var axes = new THREE.AxesHelper(0.3);
    scene.add(axes);

    /* pelvis path */
    var path = [];
    for (f = 0; f < S.n; f++) { p = point(f, 0); path.push(new THREE.Vector3(p[0], p[1], 0.002)); }
    if (path.length > 1) {
      scene.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(path),
        new THREE.LineBasicMaterial({ color: 0x999999 })));
    }

    /* the body: a cylinder per segment, a sphere per point */
    var mats = SIDE_COLOR.map(function (c) { return new THREE.MeshStandardMaterial({ color: c, roughness: 0.6 }); });
    var cyl = new THREE.CylinderGeometry(1, 1, 1, 12);
    var sph = new THREE.SphereGeometry(1, 14, 10);
    var segs = S.data.segments.map(function (s) {
      var m = new THREE.Mesh(cyl, mats[s[2]]);
      scene.add(m);
      return m;
    });
    var joints = [];
    for (var k = 0; k < S.np; k++) {
      var side = 0, name = S.data.points[k];
      if (/_r$/.test(name)) side = 1; else if (/_l$/.test(name)) side = 2;
      var j = new THREE.Mesh(sph, mats[side]);
      var r = name === 'head' ? 0.09 : 0.028;
      j.scale.set(r, r, r);
      scene.add(j);
      joints.push(j);
    }
    /* ground reaction force arrows, 1 m per body weight */
    var arrows = [0, 1].map(function (i) {
      var a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 1, i ? 0x2040c0 : 0xb31010, 0.08, 0.05);
      scene.add(a);
      return a;
    });
    var up = new THREE.Vector3(0, 1, 0), dir = new THREE.Vector3(), a3 = new THREE.Vector3(), b3 = new THREE.Vector3();

    function resize() {
      renderer.setSize(view.clientWidth, view.clientHeight);
      camera.aspect = view.clientWidth / Math.max(1, view.clientHeight);
      camera.updateProjectionMatrix();
    }
    window.addEventListener('resize', resize);
    controls(renderer.domElement);

    return function draw(fr) {
      for (var s = 0; s < segs.length; s++) {
        var sg = S.data.segments[s];
        var pa = point(fr, sg[0]), pb = point(fr, sg[1]);
        a3.set(pa[0], pa[1], pa[2]); b3.set(pb[0], pb[1], pb[2]);
        dir.subVectors(b3, a3);
        var len = dir.length();
        var m = segs[s];
        m.visible = len > 1e-6;
        if (!m.visible) continue;
        m.position.addVectors(a3, b3).multiplyScalar(0.5);
        m.quaternion.setFromUnitVectors(up, dir.normalize());
        var rad = sg[2] === 0 ? 0.022 : 0.018;
        m.scale.set(rad, len, rad);
      }
      for (var k = 0; k < joints.length; k++) {
        var q = point(fr, k);
        joints[k].position.set(q[0], q[1], q[2]);
      }
      var g = S.data.grf && S.data.grf.rows ? S.data.grf.rows[fr] : null;
      for (var i = 0; i < 2; i++) {
        var row = g ? g.slice(5 * i, 5 * i + 5) : null;
        var fz = row && row[4] != null ? row[4] : 0;
        if (!row || fz < 20 || row[0] == null || row[1] == null) { arrows[i].visible = false; continue; }
        var bw = S.data.body_weight_N || 667;
        dir.set(row[2] || 0, row[3] || 0, fz);
        var L = dir.length() / bw;
        arrows[i].visible = L > 1e-3;
        arrows[i].position.set(row[0], row[1], 0.005);
        arrows[i].setDirection(dir.normalize());
        arrows[i].setLength(Math.max(L, 0.1), 0.08, 0.05);
      }
      var e = eye();
      camera.position.set(e.eye[0], e.eye[1], e.eye[2]);
      camera.lookAt(e.target[0], e.target[1], e.target[2]);
      renderer.render(scene, camera);
    };
  }

  /* ------------------------------------------------------------------ 2-D fallback */
  function make2d() {
    var canvas = document.createElement('canvas');
    view.appendChild(canvas);
    var ctx = canvas.getContext('2d');
    function resize() { canvas.width = view.clientWidth; canvas.height = view.clientHeight; }
    resize();
    window.addEventListener('resize', resize);
    controls(canvas);
    return function draw(fr) {
      var e = eye(), W = canvas.width, H = canvas.height;
      var fx = e.target[0] - e.eye[0], fy = e.target[1] - e.eye[1], fz = e.target[2] - e.eye[2];
      var fl = Math.hypot(fx, fy, fz); fx /= fl; fy /= fl; fz /= fl;
      var rx = fy, ry = -fx, rz = 0, rl = Math.hypot(rx, ry) || 1; rx /= rl; ry /= rl;  /* right = f x Z */
      var ux = ry * fz - rz * fy, uy = rz * fx - rx * fz, uz = rx * fy - ry * fx;     /* up = right x f */
      var foc = 0.5 * H / Math.tan(20 * Math.PI / 180);
      function proj(p) {
        var dx = p[0] - e.eye[0], dy = p[1] - e.eye[1], dz = p[2] - e.eye[2];
        var z = dx * fx + dy * fy + dz * fz;
        if (z < 0.05) return null;
        return [W / 2 + foc * (dx * rx + dy * ry + dz * rz) / z, H / 2 - foc * (dx * ux + dy * uy + dz * uz) / z];
      }
      ctx.fillStyle = '#e9eef3'; ctx.fillRect(0, 0, W, H);
      ctx.strokeStyle = '#c5ced8'; ctx.lineWidth = 1;
      var c0 = point(fr, 0);
      for (var g = -5; g <= 5; g++) {
        var gx = Math.round(c0[0]) + g, gy = Math.round(c0[1]) + g;
        var a = proj([gx, c0[1] - 5, 0]), b = proj([gx, c0[1] + 5, 0]);
        if (a && b) { ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke(); }
        a = proj([c0[0] - 5, gy, 0]); b = proj([c0[0] + 5, gy, 0]);
        if (a && b) { ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke(); }
      }
      ctx.lineWidth = 4; ctx.lineCap = 'round';
      S.data.segments.forEach(function (s) {
        var pa = proj(point(fr, s[0])), pb = proj(point(fr, s[1]));
        if (!pa || !pb) return;
        ctx.strokeStyle = SIDE_CSS[s[2]];
        ctx.beginPath(); ctx.moveTo(pa[0], pa[1]); ctx.lineTo(pb[0], pb[1]); ctx.stroke();
      });
    };
  }

  /* ------------------------------------------------------------------ playback */
  function show(fr) {
    S.frame = fr;
    el('slider').value = String(fr);
    var t = S.data.t && S.data.t.length > fr ? S.data.t[fr] : 0;
    el('time').textContent = 't = ' + (t || 0).toFixed(3) + ' s';
    el('frame').textContent = '(frame ' + fr + ' / ' + S.n + ')';
    if (S.follow && S.n) {
      var p = point(fr, 0);
      S.target = [p[0], p[1], 0.9];
    }
    setTitle();
  }

  function start(d, source) {
    S.data = d;
    S.source = source;
    S.n = d.frames ? d.frames.length : 0;
    S.np = d.points ? d.points.length : 0;
    var dt = d.dt_s > 0 ? d.dt_s : 0.02;
    var note = d.message || '';
    if (!d.complete_gait_cycle && note) message(note);
    if (!S.n) { fail(note || 'no frames in playback.json'); return; }
    el('slider').max = String(S.n - 1);
    var draw;
    try {
      draw = makeThree();
      S.renderer = 'webgl';
    } catch (e) {
      view.innerHTML = '';
      draw = make2d();
      S.renderer = '2d';
      message((note ? note + ' - ' : '') + '3-D renderer unavailable (' + e.message + '): 2-D view');
    }
    setView('iso');
    show(0);
    el('play').onclick = function () { S.playing = !S.playing; el('play').textContent = S.playing ? 'pause' : 'play'; };
    el('prev').onclick = function () { S.playing = false; el('play').textContent = 'play'; step(-1); };
    el('next').onclick = function () { S.playing = false; el('play').textContent = 'play'; step(1); };
    el('speed').onchange = function () { S.speed = parseFloat(el('speed').value) || 1; };
    el('follow').onchange = function () { S.follow = el('follow').checked; };
    el('slider').oninput = function () { S.clock = parseInt(el('slider').value, 10) * dt; show(parseInt(el('slider').value, 10)); S.advanced++; };
    Array.prototype.forEach.call(document.querySelectorAll('[data-view]'), function (b) {
      b.onclick = function () { setView(b.getAttribute('data-view')); };
    });
    window.addEventListener('keydown', function (e) {
      if (e.key === ' ') { el('play').onclick(); e.preventDefault(); }
      else if (e.key === 'ArrowRight') el('next').onclick();
      else if (e.key === 'ArrowLeft') el('prev').onclick();
    });
    function step(k) {
      var fr = ((S.frame + k) % S.n + S.n) % S.n;
      S.clock = fr * dt;
      S.advanced++;
      show(fr);
    }
    /* the clock runs on a timer (it also runs under a headless browser's virtual time),
     * drawing on animation frames */
    function tick() {
      var now = (window.performance && performance.now) ? performance.now() : Date.now();
      if (S.last === null) S.last = now;
      var el_s = Math.min(0.1, (now - S.last) / 1000);
      S.last = now;
      if (S.playing) {
        S.clock += el_s * S.speed;
        if (S.clock >= S.n * dt) S.clock -= S.n * dt * Math.floor(S.clock / (S.n * dt));
        var fr = Math.min(S.n - 1, Math.floor(S.clock / dt + 1e-9));
        if (fr !== S.frame) { S.advanced++; show(fr); }
      }
    }
    setInterval(tick, 15);
    (function frame() {
      draw(S.frame);
      requestAnimationFrame(frame);
    })();
  }

  setTitle();
  load();
})();
