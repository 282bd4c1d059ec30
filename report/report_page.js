// cfplan report: the 3-D scene, drawn from the page's data island with three.js (embedded
// before this script), the time slider and the profiles' cursors. World frame z up, metres,
// one scale for x, y and z. Errors are collected on the body (data-cfplan-errors) so that a
// headless browser test can read them back; window.cfplanReport lets a test drive the page.
(function () {
  "use strict";
  var errors = [];
  window.addEventListener("error", function (e) { errors.push(String(e.message)); });
  var body = document.body;
  function finish(mode) {
    body.setAttribute("data-cfplan-rendered", mode);
    body.setAttribute("data-cfplan-errors", String(errors.length));
    // Everything is inline: a resource fetched would mean the page reaches outside the file.
    var fetched = window.performance && performance.getEntriesByType ? performance.getEntriesByType("resource").length : 0;
    body.setAttribute("data-cfplan-resources", String(fetched));
  }
  var data = JSON.parse(document.getElementById("cfplan-data").textContent);
  var host = document.getElementById("scene");
  var palette = data.palette || { meanings: {}, speed: ["#440154", "#fde725"], speed_limit_mps: 1 };
  var colourOf = function (key) { return palette.meanings[key] || "#000000"; };
  var api = { ready: false };
  window.cfplanReport = api;

  // Positions of a cfplan trajectory object: pieces of ascending coefficients.
  function evalPoly(c, t) { var v = 0; for (var i = c.length - 1; i >= 0; --i) v = v * t + c[i]; return v; }
  function derivPoly(c, t) { var v = 0; for (var i = c.length - 1; i >= 1; --i) v = v * t + i * c[i]; return v; }
  var trajectories = data.trajectories || [];
  // The state at time t (held at the end, as the firmware does): position, yaw, speed.
  function stateAt(traj, t) {
    var pieces = traj.pieces || [];
    if (!pieces.length) return null;
    var k = 0, t0 = 0;
    t = Math.max(0, t);
    while (k < pieces.length - 1 && t > t0 + pieces[k].duration) { t0 += pieces[k].duration; ++k; }
    var p = pieces[k], u = Math.min(t - t0, p.duration);
    var held = t > t0 + p.duration;
    var vel = held ? [0, 0, 0] : [derivPoly(p.x, u), derivPoly(p.y, u), derivPoly(p.z, u)];
    return {
      p: [evalPoly(p.x, u), evalPoly(p.y, u), evalPoly(p.z, u)],
      yaw: evalPoly(p.yaw || [0], u),
      v: Math.sqrt(vel[0] * vel[0] + vel[1] * vel[1] + vel[2] * vel[2])
    };
  }
  function samples(traj) {
    var out = [];
    (traj.pieces || []).forEach(function (p) {
      var n = Math.max(8, Math.min(60, Math.ceil(p.duration * 20)));
      for (var k = 0; k <= n; ++k) {
        var t = p.duration * k / n;
        var vel = [derivPoly(p.x, t), derivPoly(p.y, t), derivPoly(p.z, t)];
        out.push({ p: [evalPoly(p.x, t), evalPoly(p.y, t), evalPoly(p.z, t)], v: Math.sqrt(vel[0] * vel[0] + vel[1] * vel[1] + vel[2] * vel[2]) });
      }
    });
    return out;
  }
  // The speed colours: a fraction of the velocity limit through the island's colour stops.
  function hexRgb(h) { var n = parseInt(h.slice(1), 16); return [(n >> 16) & 255, (n >> 8) & 255, n & 255]; }
  var stops = palette.speed.map(hexRgb);
  function speedRgb(v) {
    var f = Math.max(0, Math.min(1, v / (palette.speed_limit_mps || 1))) * (stops.length - 1);
    var k = Math.min(stops.length - 2, Math.floor(f)), u = f - k;
    return [0, 1, 2].map(function (c) { return (stops[k][c] * (1 - u) + stops[k + 1][c] * u) / 255; });
  }

  // Tooltips: the names of what is under the mouse, in the 3-D view and on the profiles.
  var tooltip = document.getElementById("tooltip");
  function showTip(text, x, y) {
    if (!tooltip) return;
    tooltip.textContent = text;
    tooltip.style.left = (x + 14) + "px";
    tooltip.style.top = (y + 14) + "px";
    tooltip.hidden = false;
  }
  function hideTip() { if (tooltip) tooltip.hidden = true; }

  // The time slider moves the position markers (3-D) and every profile's cursor.
  var slider = document.getElementById("time-slider");
  var readout = document.getElementById("time-readout");
  var profiles = Array.prototype.slice.call(document.querySelectorAll("svg.profile[data-item]"));
  var positionMarkers = [];  // one a trajectory, set once the scene exists
  var redraw = function () {};
  function fixed(v, d) { var s = v.toFixed(d); return /^-0\.?0*$/.test(s) ? s.slice(1) : s; }
  function setTime(t) {
    t = Math.max(0, Number(t) || 0);
    var first = null;
    trajectories.forEach(function (traj, i) {
      var s = stateAt(traj, Math.min(t, traj.duration_s || 0));
      if (!s) return;
      if (!first) first = s;
      if (positionMarkers[i]) positionMarkers[i].position.set(s.p[0], s.p[1], s.p[2]);
    });
    profiles.forEach(function (svg) {
      var cursor = svg.querySelector("line.cursor");
      if (!cursor) return;
      var x0 = Number(svg.getAttribute("data-x0")), x1 = Number(svg.getAttribute("data-x1")), t1 = Number(svg.getAttribute("data-t1")) || 1;
      var x = x0 + (x1 - x0) * Math.min(1, t / t1);
      cursor.setAttribute("x1", String(x));
      cursor.setAttribute("x2", String(x));
      cursor.setAttribute("visibility", "visible");
    });
    if (readout) {
      readout.setAttribute("data-t", String(t));
      if (first) {
        readout.setAttribute("data-position", JSON.stringify(first.p));
        readout.textContent = "t = " + fixed(t, 2) + " s: x " + fixed(first.p[0], 3) + ", y " + fixed(first.p[1], 3) + ", z " + fixed(first.p[2], 3) +
          " m, yaw " + fixed(first.yaw, 2) + " rad, speed " + fixed(first.v, 2) + " m/s" + (trajectories.length > 1 ? " (" + trajectories[0].label + ")" : "");
      } else {
        readout.textContent = "t = " + fixed(t, 2) + " s";
      }
    }
    redraw();
  }
  api.setTime = function (t) { if (slider) slider.value = String(t); setTime(t); };
  api.stateAt = function (i, t) { return stateAt(trajectories[i], t); };
  if (slider) slider.addEventListener("input", function () { setTime(slider.value); });
  function profileTime(svg, e) {
    var box = svg.getBoundingClientRect();
    var vb = svg.viewBox && svg.viewBox.baseVal ? svg.viewBox.baseVal.width : box.width;
    var x = (e.clientX - box.left) * vb / (box.width || 1);
    var x0 = Number(svg.getAttribute("data-x0")), x1 = Number(svg.getAttribute("data-x1")), t1 = Number(svg.getAttribute("data-t1")) || 1;
    return Math.max(0, Math.min(t1, (x - x0) / (x1 - x0) * t1));
  }
  profiles.forEach(function (svg) {
    svg.addEventListener("mousemove", function (e) {
      var t = profileTime(svg, e);
      api.setTime(t);
      var title = e.target && e.target.querySelector ? e.target.querySelector("title") : null;
      showTip((title ? title.textContent + "\n" : "") + "t = " + fixed(t, 2) + " s", e.clientX, e.clientY);
    });
    svg.addEventListener("mouseleave", hideTip);
  });

  function webglAvailable() {
    try {
      var c = document.createElement("canvas");
      return !!(window.WebGLRenderingContext && (c.getContext("webgl") || c.getContext("experimental-webgl")));
    } catch (e) { return false; }
  }
  if (typeof THREE === "undefined" || !webglAvailable()) {
    host.textContent = "The 3-D view needs WebGL, which this browser does not offer; the profiles below are complete.";
    setTime(0);
    finish("fallback");
    return;
  }

  var scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf7f7f7);
  var layers = {};
  function layer(name) {
    if (!layers[name]) { layers[name] = new THREE.Group(); layers[name].name = name; scene.add(layers[name]); }
    return layers[name];
  }
  var frame = data.frame || { step_m: 1, floor_z: 0, min: [-1, -1, 0], max: [1, 1, 1], ticks: { x: [], y: [], z: [] }, labels: { x: [], y: [], z: [] } };
  var step = frame.step_m || 1;
  var dotSize = 0.05 * Math.max(0.1, Math.min(4, step));  // markers keep their size against the grid
  function v3(p) { return new THREE.Vector3(p[0], p[1], p[2]); }
  function line(points, color, group) {
    var g = new THREE.BufferGeometry().setFromPoints(points.map(v3));
    group.add(new THREE.Line(g, new THREE.LineBasicMaterial({ color: color })));
  }
  var pickable = [];
  // Unlit: each meaning is drawn in exactly its legend's colour.
  // On top: drawn after everything else and not hidden (a marker at an obstacle's surface
  // would otherwise sit inside its translucent faces; "transparent" puts it in the pass
  // after them, at full opacity).
  function dot(p, colour, radius, group, title, shape, onTop) {
    var geometry = shape === "cube" ? new THREE.BoxGeometry(2 * radius, 2 * radius, 2 * radius) : new THREE.SphereGeometry(radius, 14, 10);
    var m = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ color: new THREE.Color(colour), depthTest: !onTop, transparent: !!onTop }));
    if (onTop) m.renderOrder = 10;
    m.position.copy(v3(p));
    m.userData.title = title || "";
    group.add(m);
    pickable.push(m);
    return m;
  }
  // Labels keep their size on the screen (a fraction of the view's height), readable near and far.
  function label(text, p, group, size, colour, align) {
    var c = document.createElement("canvas");
    c.width = 256; c.height = 64;
    var ctx = c.getContext("2d");
    ctx.font = "30px sans-serif";
    ctx.fillStyle = colour || "#222";
    ctx.textAlign = align || "left";
    ctx.fillText(text, align === "center" ? 128 : 4, 42);
    var s = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(c), depthTest: false, sizeAttenuation: false }));
    s.scale.set(4 * size, size, 1);
    s.position.set(p[0], p[1], p[2]);
    group.add(s);
    return s;
  }

  // The floor grid and the axes, ticked in metres (the island's frame: one step for all).
  var grid = layer("grid");
  var z0 = frame.floor_z, gmin = frame.min, gmax = frame.max;
  var gridPoints = [];
  frame.ticks.x.forEach(function (x) { gridPoints.push(x, gmin[1], z0, x, gmax[1], z0); });
  frame.ticks.y.forEach(function (y) { gridPoints.push(gmin[0], y, z0, gmax[0], y, z0); });
  var gridGeometry = new THREE.BufferGeometry();
  gridGeometry.setAttribute("position", new THREE.Float32BufferAttribute(gridPoints, 3));
  grid.add(new THREE.LineSegments(gridGeometry, new THREE.LineBasicMaterial({ color: 0xcfcfcf })));
  var corner = [gmin[0], gmin[1], z0];
  line([corner, [gmax[0], gmin[1], z0]], 0x333333, grid);
  line([corner, [gmin[0], gmax[1], z0]], 0x333333, grid);
  line([corner, [gmin[0], gmin[1], gmax[2]]], 0x333333, grid);
  var tickSize = 0.045, off = 0.3 * step;
  frame.ticks.x.forEach(function (x, k) { label(frame.labels.x[k], [x, gmin[1] - off, z0], grid, tickSize, "#333", "center"); });
  frame.ticks.y.forEach(function (y, k) { label(frame.labels.y[k], [gmin[0] - off, y, z0], grid, tickSize, "#333", "center"); });
  frame.ticks.z.forEach(function (z, k) { label(frame.labels.z[k], [gmin[0] - off, gmin[1] - off, z], grid, tickSize, "#333", "center"); });
  label("x (m)", [(gmin[0] + gmax[0]) / 2, gmin[1] - 2.2 * off, z0], grid, 1.2 * tickSize, "#000", "center");
  label("y (m)", [gmin[0] - 2.2 * off, (gmin[1] + gmax[1]) / 2, z0], grid, 1.2 * tickSize, "#000", "center");
  label("z (m)", [gmin[0] - off, gmin[1] - off, gmax[2] + off], grid, 1.2 * tickSize, "#000", "center");

  var m = data.mission || {};
  if (m.workspace) {
    var box = new THREE.Box3(v3(m.workspace.min), v3(m.workspace.max));
    layer("workspace").add(new THREE.Box3Helper(box, new THREE.Color(0x888888)));
  }
  var obstacleMaterial = new THREE.MeshLambertMaterial({ color: new THREE.Color("#9E9E9E"), transparent: true, opacity: 0.7 });
  (m.obstacles || []).forEach(function (o) {
    var mesh;
    if (o.kind === "box") {
      mesh = new THREE.Mesh(new THREE.BoxGeometry(o.size[0], o.size[1], o.size[2]), obstacleMaterial);
      mesh.position.copy(v3(o.center));
      // R = Rz(yaw) Ry(pitch) Rx(roll): three's "ZYX" order applies x first.
      mesh.rotation.set(o.rotation[0], o.rotation[1], o.rotation[2], "ZYX");
    } else if (o.kind === "sphere") {
      mesh = new THREE.Mesh(new THREE.SphereGeometry(o.radius, 24, 16), obstacleMaterial);
      mesh.position.copy(v3(o.center));
    } else if (o.kind === "cylinder") {
      mesh = new THREE.Mesh(new THREE.CylinderGeometry(o.radius, o.radius, o.height, 24), obstacleMaterial);
      mesh.rotation.x = Math.PI / 2;  // three's cylinders stand along y; ours along z
      mesh.position.copy(v3(o.center));
    } else {
      var g = new THREE.BufferGeometry();
      g.setAttribute("position", new THREE.Float32BufferAttribute(o.vertices, 3));
      g.setIndex(o.triangles);
      g.computeVertexNormals();
      mesh = new THREE.Mesh(g, obstacleMaterial);
    }
    mesh.userData.title = "obstacle " + o.id;
    layer("obstacles").add(mesh);
    pickable.push(mesh);
  });
  (m.waypoints || []).forEach(function (w) {
    var key = "waypoint_" + Math.max(1, Math.min(4, w.priority));
    dot(w.position, colourOf(key), dotSize, layer("waypoints"), w.id + " (priority " + w.priority + ")");
    // sprites: ids readable from any side
    label(w.id, [w.position[0], w.position[1], w.position[2] + 2 * dotSize], layer("waypoints"), 0.04, "#222", "center");
  });
  if (m.start) dot(m.start, colourOf("start"), 1.2 * dotSize, layer("waypoints"), "start", "cube");
  if (m.finish) dot(m.finish, colourOf("finish"), 1.2 * dotSize, layer("waypoints"), "finish", "cube");
  if (m.route && m.route.length > 1) line(m.route, 0x888888, layer("route"));
  (m.legs || []).forEach(function (l) {
    if (l.exact && l.exact.length > 1) line(l.exact, 0xAA4499, layer("legs"));
  });

  // One trajectory is coloured by speed (a fraction of the velocity limit, the colour bar
  // in the legend); several (a fleet, a batch) each in the colour the legend names.
  var sizes = { violation: 1.5, min_clearance: 1.3, closest_approach: 1.3, blob: 0.9 };
  trajectories.forEach(function (traj, index) {
    var s = samples(traj);
    if (s.length < 2) return;
    var positions = [], colours = [];
    var own = traj.colour ? new THREE.Color(traj.colour) : null;
    s.forEach(function (q) {
      positions.push(q.p[0], q.p[1], q.p[2]);
      var c = own ? [own.r, own.g, own.b] : speedRgb(q.v);
      colours.push(c[0], c[1], c[2]);
    });
    var g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.Float32BufferAttribute(positions, 3));
    g.setAttribute("color", new THREE.Float32BufferAttribute(colours, 3));
    layer("trajectories").add(new THREE.Line(g, new THREE.LineBasicMaterial({ vertexColors: true })));
    (traj.markers || []).forEach(function (mk) {
      dot(mk.position, colourOf(mk.kind), (sizes[mk.kind] || 1) * dotSize, layer("markers"), traj.label + ": " + mk.label, "sphere", true);
    });
    var marker = dot(s[0].p, colourOf("position"), 1.7 * dotSize, layer("position"), "position at the slider's time: " + traj.label);
    marker.add(new THREE.Mesh(new THREE.SphereGeometry(1.7 * dotSize * 1.02, 10, 6), new THREE.MeshBasicMaterial({ color: 0x000000, wireframe: true })));
    positionMarkers[index] = marker;
  });
  if (data.simulation && data.simulation.flown && data.simulation.flown.length > 1) {
    line(data.simulation.flown, 0x333333, layer("flown"));  // the simulated flight against the plan
  }

  scene.add(new THREE.AmbientLight(0xffffff, 0.6));
  var sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(1, -2, 3);
  scene.add(sun);

  var width = host.clientWidth || 800, height = host.clientHeight || 560;
  var camera = new THREE.PerspectiveCamera(45, width / height, 0.01, 1000);
  camera.up.set(0, 0, 1);
  var target = new THREE.Vector3((gmin[0] + gmax[0]) / 2, (gmin[1] + gmax[1]) / 2, (z0 + gmax[2]) / 2);
  var radius = 1.8 * Math.max(gmax[0] - gmin[0], gmax[1] - gmin[1], gmax[2] - z0, 0.2);
  var azimuth = -Math.PI / 3, elevation = 0.6;
  function place() {
    camera.position.set(target.x + radius * Math.cos(elevation) * Math.cos(azimuth),
                        target.y + radius * Math.cos(elevation) * Math.sin(azimuth),
                        target.z + radius * Math.sin(elevation));
    camera.lookAt(target);
    camera.updateMatrixWorld();
  }
  camera.near = Math.max(1e-4, radius / 1000);
  camera.far = radius * 100;
  camera.updateProjectionMatrix();
  var renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(width, height);
  host.appendChild(renderer.domElement);
  function render() { place(); renderer.render(scene, camera); }
  redraw = render;

  // Orbit: drag rotates about the scene's centre, the wheel zooms; hovering names things.
  var dragging = null;
  var canvas = renderer.domElement;
  canvas.addEventListener("mousedown", function (e) { dragging = [e.clientX, e.clientY]; hideTip(); });
  window.addEventListener("mouseup", function () { dragging = null; });
  window.addEventListener("mousemove", function (e) {
    if (!dragging) return;
    azimuth -= (e.clientX - dragging[0]) * 0.01;
    elevation = Math.max(-1.5, Math.min(1.5, elevation + (e.clientY - dragging[1]) * 0.01));
    dragging = [e.clientX, e.clientY];
    render();
  });
  canvas.addEventListener("wheel", function (e) {
    e.preventDefault();
    radius *= e.deltaY > 0 ? 1.1 : 1 / 1.1;
    render();
  }, { passive: false });
  var raycaster = new THREE.Raycaster();
  function visible(o) { for (; o; o = o.parent) { if (!o.visible) return false; } return true; }
  canvas.addEventListener("mousemove", function (e) {
    if (dragging) return;
    var r = canvas.getBoundingClientRect();
    var ndc = new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
    raycaster.setFromCamera(ndc, camera);
    var hits = raycaster.intersectObjects(pickable.filter(visible), false);
    var hit = hits.length ? hits[0].object : null;
    // A marker in front of or inside an obstacle is what one means to name.
    for (var k = 0; k < hits.length; ++k) {
      if (hits[k].object.parent !== layers.obstacles) { hit = hits[k].object; break; }
    }
    if (hit && hit.userData.title) showTip(hit.userData.title, e.clientX, e.clientY);
    else hideTip();
  });
  canvas.addEventListener("mouseleave", hideTip);

  var toggles = document.getElementById("layers");
  Object.keys(layers).forEach(function (name) {
    var l = document.createElement("label");
    var check = document.createElement("input");
    check.type = "checkbox";
    check.checked = true;
    check.addEventListener("change", function () { layers[name].visible = check.checked; render(); });
    l.appendChild(check);
    l.appendChild(document.createTextNode(" " + name));
    toggles.appendChild(l);
  });
  // For tests and tools: a point's place on the page, the position markers.
  api.project = function (p) {
    place();
    var v = v3(p).project(camera), r = canvas.getBoundingClientRect();
    return { x: r.left + (v.x + 1) / 2 * r.width, y: r.top + (1 - v.y) / 2 * r.height };
  };
  api.markerPosition = function (i) { var q = positionMarkers[i]; return q ? q.position.toArray() : null; };
  api.layers = layers;
  api.scale = function () { return scene.scale.toArray().concat(grid.scale.toArray()); };
  setTime(0);
  api.ready = true;
  finish("webgl");
})();
