// screwkit's 3D view: the mechanism drawn as its bars on a 2D canvas (orthographic, depth
// sorted), the frames of view-data.js (window.SCREWKIT_VIEW_DATA) scrubbed by a slider or
// played. Drag to orbit, wheel to zoom, shift-drag to pan, double-click to reset; hovering a
// bar names its body and gives the hovered point's coordinates. Offline: no network, no
// library. window.screwkitView is a hook for tests (scripts/test-browser).
(function () {
  "use strict";
  var data = window.SCREWKIT_VIEW_DATA;
  var canvas = document.getElementById("view3d-canvas");
  if (!data || !canvas || !canvas.getContext) {
    return;
  }
  var ctx = canvas.getContext("2d");
  var slider = document.getElementById("view3d-slider");
  var play = document.getElementById("view3d-play");
  var label = document.getElementById("view3d-label");
  var hover = document.getElementById("view3d-hover");
  var reset = document.getElementById("view3d-reset");
  var unit = data.unit;
  var frames = data.frames.map(function (f) {
    return f.p.map(function (c) { return c * unit; });
  });
  var nv = data.vertices.length;
  var segments = [];
  data.bodies.forEach(function (b, bi) {
    for (var k = 0; k + 1 < b.segments.length; k += 2) {
      segments.push({ body: bi, a: b.segments[k], b: b.segments[k + 1] });
    }
  });

  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function cross(a, b) {
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  }
  function scale(a, s) { return [a[0] * s, a[1] * s, a[2] * s]; }
  function add(a, b) { return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]; }
  function normalize(a) {
    var n = Math.sqrt(dot(a, a)) || 1;
    return scale(a, 1 / n);
  }
  // Rotate v about the unit axis k by angle t (Rodrigues).
  function rotate(v, k, t) {
    var c = Math.cos(t), s = Math.sin(t);
    return add(add(scale(v, c), scale(cross(k, v), s)), scale(k, dot(k, v) * (1 - c)));
  }
  function vertex(f, i) {
    var p = frames[f];
    return [p[3 * i], p[3 * i + 1], p[3 * i + 2]];
  }

  // The radius that holds every frame, about the camera's centre.
  var centre = data.camera.center.slice();
  var radius = 0;
  for (var f = 0; f < frames.length; f++) {
    for (var i = 0; i < nv; i++) {
      var d = sub(vertex(f, i), centre);
      radius = Math.max(radius, Math.sqrt(dot(d, d)));
    }
  }
  if (!(radius > 0)) {
    radius = data.size > 0 ? data.size / 2 : 1;
  }

  var cam;
  function resetCamera() {
    cam = {
      right: normalize(data.camera.right.slice()),
      up: normalize(data.camera.up.slice()),
      zoom: 1,
      pan: [0, 0]
    };
  }
  resetCamera();
  var current = Math.max(0, Math.min(frames.length - 1, data.start || 0));
  var hovered = null;

  function size() {
    var w = canvas.clientWidth || canvas.width;
    var h = canvas.clientHeight || canvas.height;
    return [w, h];
  }
  function pixelsPerMetre() {
    var s = size();
    return 0.45 * Math.min(s[0], s[1]) / radius * cam.zoom;
  }
  // World point → canvas CSS pixels (x right, y down) and depth (towards the viewer).
  function project(p) {
    var s = size();
    var k = pixelsPerMetre();
    var d = sub(p, centre);
    var toward = cross(cam.right, cam.up);
    return [
      s[0] / 2 + cam.pan[0] + k * dot(d, cam.right),
      s[1] / 2 + cam.pan[1] - k * dot(d, cam.up),
      dot(d, toward)
    ];
  }

  function drawn() {
    return segments.map(function (g) {
      var pa = project(vertex(current, g.a));
      var pb = project(vertex(current, g.b));
      return {
        body: data.bodies[g.body].name, bodyIndex: g.body, a: g.a, b: g.b,
        x1: pa[0], y1: pa[1], x2: pb[0], y2: pb[1], depth: (pa[2] + pb[2]) / 2
      };
    });
  }

  function draw() {
    var s = size();
    var dpr = window.devicePixelRatio || 1;
    var w = Math.round(s[0] * dpr), h = Math.round(s[1] * dpr);
    if (canvas.width !== w || canvas.height !== h) {
      canvas.width = w;
      canvas.height = h;
    }
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = "#ffffff";
    ctx.fillRect(0, 0, s[0], s[1]);
    var segs = drawn().sort(function (p, q) { return p.depth - q.depth; });
    ctx.lineCap = "round";
    segs.forEach(function (g) {
      var b = data.bodies[g.bodyIndex];
      ctx.strokeStyle = b.colour;
      ctx.lineWidth = (b.ground ? 3.5 : 2.5) + (hovered && hovered.bodyIndex === g.bodyIndex ? 2 : 0);
      ctx.beginPath();
      ctx.moveTo(g.x1, g.y1);
      ctx.lineTo(g.x2, g.y2);
      ctx.stroke();
    });
    ctx.fillStyle = "#222222";
    for (var i = 0; i < nv; i++) {
      var p = project(vertex(current, i));
      ctx.beginPath();
      ctx.arc(p[0], p[1], 2.2, 0, 2 * Math.PI);
      ctx.fill();
    }
    if (slider) {
      slider.value = String(current);
    }
    if (label) {
      label.textContent = frameLabel(current);
    }
  }

  function fmt(x) {
    var r = Number(x.toPrecision(4));
    return (r === 0 ? 0 : r).toString();
  }
  function frameLabel(f) {
    var v = data.frames[f].values;
    var parts = data.quantities.map(function (q, i) {
      var u = q.unit === "deg" ? "°" : " " + q.unit;
      return q.name + " = " + fmt(v[i]) + u;
    });
    if (frames.length > 1) {
      parts.push("frame " + (f + 1) + " of " + frames.length);
    }
    return parts.join(", ");
  }

  function setFrame(f) {
    var n = Math.round(Number(f));
    if (!isFinite(n)) {
      return current;
    }
    current = Math.max(0, Math.min(frames.length - 1, n));
    hovered = null;
    draw();
    return current;
  }

  // The drawn segment nearest to canvas point (x, y), within 8 px; the front one on a tie.
  function pick(x, y) {
    var best = null;
    drawn().forEach(function (g) {
      var dx = g.x2 - g.x1, dy = g.y2 - g.y1;
      var l2 = dx * dx + dy * dy;
      var t = l2 > 0 ? Math.max(0, Math.min(1, ((x - g.x1) * dx + (y - g.y1) * dy) / l2)) : 0;
      var ex = g.x1 + t * dx - x, ey = g.y1 + t * dy - y;
      var dist = Math.sqrt(ex * ex + ey * ey);
      if (dist <= 8 && (!best || dist < best.dist - 0.5 || (Math.abs(dist - best.dist) <= 0.5 && g.depth > best.depth))) {
        best = { dist: dist, depth: g.depth, t: t, seg: g };
      }
    });
    if (!best) {
      return null;
    }
    var g = best.seg;
    var pa = vertex(current, g.a), pb = vertex(current, g.b);
    var p = add(pa, scale(sub(pb, pa), best.t));
    return {
      body: g.body, bodyIndex: g.bodyIndex, point: p,
      text: g.body + " (bar " + data.vertices[g.a] + " – " + data.vertices[g.b] + "): (" +
        p.map(fmt).join(", ") + ") m"
    };
  }

  var drag = null;
  canvas.addEventListener("mousedown", function (e) {
    drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey };
    e.preventDefault();
  });
  window.addEventListener("mouseup", function () { drag = null; });
  window.addEventListener("mousemove", function (e) {
    if (!drag) {
      return;
    }
    var dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag.x = e.clientX;
    drag.y = e.clientY;
    if (drag.pan) {
      cam.pan = [cam.pan[0] + dx, cam.pan[1] + dy];
    } else {
      // Turntable about the screen's vertical, then tilt about its horizontal.
      var a = -dx * 0.01, b = -dy * 0.01;
      cam.right = normalize(rotate(cam.right, cam.up, a));
      cam.up = normalize(rotate(cam.up, cam.right, b));
      cam.right = normalize(cross(cam.up, cross(cam.right, cam.up)));
    }
    draw();
  });
  canvas.addEventListener("wheel", function (e) {
    e.preventDefault();
    cam.zoom = Math.max(0.1, Math.min(50, cam.zoom * Math.exp(-e.deltaY * 0.0015)));
    draw();
  }, { passive: false });
  canvas.addEventListener("dblclick", function () { resetCamera(); draw(); });
  canvas.addEventListener("mousemove", function (e) {
    if (drag) {
      return;
    }
    var r = canvas.getBoundingClientRect();
    var h = pick(e.clientX - r.left, e.clientY - r.top);
    if ((h ? h.text : null) !== (hovered ? hovered.text : null)) {
      hovered = h;
      if (hover) {
        hover.textContent = h ? h.text : "Hover a bar for its body and the point's coordinates.";
      }
      draw();
    }
  });
  if (reset) {
    reset.addEventListener("click", function () { resetCamera(); draw(); });
  }
  if (slider) {
    slider.addEventListener("input", function () { stop(); setFrame(slider.value); });
  }
  var timer = null;
  function stop() {
    if (timer !== null) {
      clearInterval(timer);
      timer = null;
    }
    if (play) {
      play.textContent = "Play";
    }
  }
  if (play) {
    play.addEventListener("click", function () {
      if (timer !== null) {
        stop();
        return;
      }
      if (current >= frames.length - 1) {
        setFrame(0);
      }
      play.textContent = "Pause";
      // The whole motion in about four seconds, at most 25 frames a second.
      timer = setInterval(function () {
        if (current >= frames.length - 1) {
          stop();
          return;
        }
        setFrame(current + 1);
      }, Math.max(40, 4000 / frames.length));
    });
  }
  window.addEventListener("resize", draw);

  window.screwkitView = {
    frames: frames.length,
    frame: function () { return current; },
    setFrame: setFrame,
    segments: drawn,
    positions: function (f) {
      var k = f === undefined ? current : f;
      var out = [];
      for (var i = 0; i < nv; i++) {
        out.push(vertex(k, i));
      }
      return out;
    },
    project: project,
    pixelsPerMetre: pixelsPerMetre,
    pick: pick,
    label: function () { return frameLabel(current); },
    data: data
  };
  draw();
})();
