// The 3D viewer of Facet's report.html. The page carries the scene as JSON in
// <script id="facet-scene" type="application/json">; this script (bundled with three.js by
// esbuild at build time and inlined into the page by the facet binary) draws it into
// #facet-viewer: the cloud coloured by plane, label, class or height, the polygon model, the
// trajectories, and a legend. When the first frame is drawn it sets
// document.body.dataset.viewer = "ready" (or "error" with #viewer-status saying why), which the
// browser test waits for.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { decodeFloat32, decodeUint32, heightColour, hexColour } from './scene_data.js';

function fail(status, message) {
  status.textContent = message;
  document.body.dataset.viewer = 'error';
}

function buildPoints(scene, points) {
  const xyz = decodeFloat32(points.xyz);
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(xyz, 3));
  const colours = new Float32Array(xyz.length);
  geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
  const material = new THREE.PointsMaterial({ size: points.size_m || 0.01, vertexColors: true });
  const object = new THREE.Points(geometry, material);
  scene.add(object);
  return { object, xyz, colours, geometry };
}

function buildMesh(scene, mesh) {
  const positions = decodeFloat32(mesh.positions);
  const indices = decodeUint32(mesh.indices);
  const trianglePlane = decodeUint32(mesh.triangle_plane);
  // Non-indexed so that every triangle carries its own colour.
  const flat = new Float32Array(indices.length * 3);
  for (let i = 0; i < indices.length; ++i) {
    flat[3 * i] = positions[3 * indices[i]];
    flat[3 * i + 1] = positions[3 * indices[i] + 1];
    flat[3 * i + 2] = positions[3 * indices[i] + 2];
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(flat, 3));
  const colours = new Float32Array(flat.length);
  geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
  geometry.computeVertexNormals();
  const material = new THREE.MeshLambertMaterial({
    vertexColors: true, side: THREE.DoubleSide, transparent: true, opacity: 0.85,
  });
  const object = new THREE.Mesh(geometry, material);
  const edges = new THREE.LineSegments(new THREE.EdgesGeometry(geometry, 1),
    new THREE.LineBasicMaterial({ color: 0x111111 }));
  object.add(edges);
  scene.add(object);
  return { object, colours, trianglePlane, geometry };
}

function buildTrajectory(scene, trajectory) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(trajectory.xyz), 3));
  const line = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: hexColour(trajectory.colour) }));
  scene.add(line);
  return line;
}

// The colour of a point or triangle with per-point ids under `mode`, from the scene's tables.
function colourTable(data, mode) {
  const table = new Map();
  const entries = (data.legend && data.legend[mode]) || [];
  for (const e of entries) table.set(e.id, hexColour(e.colour));
  return table;
}

function paint(target, ids, table, fallback) {
  for (let i = 0; i < ids.length; ++i) {
    const c = table.get(ids[i]) || fallback;
    target[3 * i] = c.r; target[3 * i + 1] = c.g; target[3 * i + 2] = c.b;
  }
}

function recolour(data, cloud, model, mode) {
  const unexplained = new THREE.Color(0x9a9a9a);
  if (cloud) {
    const field = data.points.fields[mode];
    if (mode === 'height' || !field) {
      const up = new THREE.Vector3().fromArray(data.up || [0, 0, 1]);
      let lo = Infinity; let hi = -Infinity;
      const h = new Float32Array(cloud.xyz.length / 3);
      for (let i = 0; i < h.length; ++i) {
        h[i] = cloud.xyz[3 * i] * up.x + cloud.xyz[3 * i + 1] * up.y + cloud.xyz[3 * i + 2] * up.z;
        lo = Math.min(lo, h[i]); hi = Math.max(hi, h[i]);
      }
      for (let i = 0; i < h.length; ++i) {
        const c = heightColour((h[i] - lo) / Math.max(hi - lo, 1e-9));
        cloud.colours[3 * i] = c[0]; cloud.colours[3 * i + 1] = c[1]; cloud.colours[3 * i + 2] = c[2];
      }
    } else {
      paint(cloud.colours, decodeUint32(field), colourTable(data, mode), unexplained);
    }
    cloud.geometry.attributes.color.needsUpdate = true;
  }
  if (model) {
    // Triangles carry plane ids; a label mode maps plane -> label through the legend's planes.
    let table = colourTable(data, 'plane');
    if (mode === 'label' && data.plane_label) {
      const labels = colourTable(data, 'label');
      table = new Map();
      for (const [plane, label] of Object.entries(data.plane_label)) table.set(Number(plane), labels.get(label));
    }
    const perVertex = new Uint32Array(model.trianglePlane.length * 3);
    for (let t = 0; t < model.trianglePlane.length; ++t) perVertex.fill(model.trianglePlane[t], 3 * t, 3 * t + 3);
    paint(model.colours, perVertex, table, unexplained);
    model.geometry.attributes.color.needsUpdate = true;
  }
}

function showLegend(data, mode, element) {
  element.replaceChildren();
  const entries = (data.legend && data.legend[mode]) || [];
  const title = document.createElement('div');
  title.className = 'legend-title';
  title.textContent = mode === 'height' ? 'height along up: low (blue) to high (red)' : `${mode} (${entries.length})`;
  element.appendChild(title);
  for (const e of entries.slice(0, 40)) {
    const row = document.createElement('div');
    row.className = 'legend-row';
    const swatch = document.createElement('span');
    swatch.className = 'swatch';
    swatch.style.background = e.colour;
    row.appendChild(swatch);
    row.appendChild(document.createTextNode(`${e.name}${e.count !== undefined ? ` — ${e.count} points` : ''}`));
    element.appendChild(row);
  }
  if (entries.length > 40) {
    const more = document.createElement('div');
    more.textContent = `… and ${entries.length - 40} more`;
    element.appendChild(more);
  }
}

function frameCamera(camera, controls, box, up) {
  const centre = box.getCenter(new THREE.Vector3());
  const size = box.getSize(new THREE.Vector3()).length() || 1;
  camera.up.copy(up);
  if (box.containsPoint(new THREE.Vector3())) {
    // The sensor was inside (a map of a room): look down on it obliquely from outside.
    const side = new THREE.Vector3(1, 1, 1).projectOnPlane(up).normalize().negate();
    camera.position.copy(centre).add(side.add(up.clone().multiplyScalar(0.9)).normalize().multiplyScalar(0.8 * size));
  } else {
    // One frame: look from just behind and above the sensor (the origin of its frame).
    const eye = up.clone().multiplyScalar(0.12 * size);
    camera.position.copy(eye.add(eye.clone().sub(centre).normalize().multiplyScalar(0.08 * size)));
  }
  camera.near = size / 1000; camera.far = size * 20;
  camera.updateProjectionMatrix();
  controls.target.copy(centre);
  controls.update();
}

function main() {
  const container = document.getElementById('facet-viewer');
  const status = document.getElementById('viewer-status');
  const source = document.getElementById('facet-scene');
  if (!container || !status || !source) return;
  let data;
  try {
    data = JSON.parse(source.textContent);
  } catch (e) {
    fail(status, `scene data unreadable: ${e.message}`);
    return;
  }
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    fail(status, `WebGL is not available in this browser: ${e.message}`);
    return;
  }
  const width = container.clientWidth || 900;
  const height = container.clientHeight || 560;
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(width, height);
  container.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x1d2230);
  scene.add(new THREE.AmbientLight(0xffffff, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.4);
  sun.position.set(1, 2, 3);
  scene.add(sun);
  const camera = new THREE.PerspectiveCamera(55, width / height, 0.01, 1000);
  const controls = new OrbitControls(camera, renderer.domElement);

  const cloud = data.points && data.points.count > 0 ? buildPoints(scene, data.points) : null;
  const model = data.mesh && data.mesh.triangles > 0 ? buildMesh(scene, data.mesh) : null;
  const trajectories = (data.trajectories || []).map((t) => buildTrajectory(scene, t));
  const box = new THREE.Box3();
  if (cloud) box.expandByObject(cloud.object);
  if (model) box.expandByObject(model.object);
  for (const t of trajectories) box.expandByObject(t);
  if (box.isEmpty()) box.set(new THREE.Vector3(-1, -1, -1), new THREE.Vector3(1, 1, 1));
  const up = new THREE.Vector3().fromArray(data.up || [0, 0, 1]);
  frameCamera(camera, controls, box, up);

  const legend = document.getElementById('viewer-legend');
  const modes = data.modes && data.modes.length ? data.modes : ['height'];
  let mode = modes[0];
  const setMode = (m) => {
    mode = m;
    recolour(data, cloud, model, mode);
    if (legend) showLegend(data, mode, legend);
    for (const b of document.querySelectorAll('[data-colour-mode]')) b.classList.toggle('active', b.dataset.colourMode === mode);
  };
  const modeBar = document.getElementById('viewer-modes');
  if (modeBar) {
    for (const m of modes) {
      const b = document.createElement('button');
      b.textContent = `colour by ${m}`;
      b.dataset.colourMode = m;
      b.addEventListener('click', () => setMode(m));
      modeBar.appendChild(b);
    }
    const toggles = [['points', cloud && cloud.object], ['polygons', model && model.object]];
    trajectories.forEach((t, i) => toggles.push([`trajectory: ${data.trajectories[i].name}`, t]));
    for (const [name, object] of toggles) {
      if (!object) continue;
      const label = document.createElement('label');
      const box2 = document.createElement('input');
      box2.type = 'checkbox';
      box2.checked = true;
      box2.addEventListener('change', () => { object.visible = box2.checked; });
      label.appendChild(box2);
      label.appendChild(document.createTextNode(` ${name}`));
      modeBar.appendChild(label);
    }
  }
  setMode(mode);

  const draw = () => renderer.render(scene, camera);
  controls.addEventListener('change', draw);
  window.addEventListener('resize', () => {
    const w = container.clientWidth || width;
    const h = container.clientHeight || height;
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    renderer.setSize(w, h);
    draw();
  });
  draw();
  status.textContent = `${cloud ? data.points.count : 0} points, ${model ? data.mesh.triangles : 0} triangles` +
    `${trajectories.length ? `, ${trajectories.length} trajectories` : ''} — drag to rotate, scroll to zoom`;
  document.body.dataset.viewer = 'ready';
}

main();
