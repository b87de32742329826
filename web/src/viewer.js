// The 3D viewer of a sherd result page (NAME.html, written by
// src/report/write_html.cpp). Everything it shows is in the page: the report as
// JSON in #sherd-meta, the mesh as base64 of one zlib stream in #sherd-data
// (layout in decode() below and in write_html.cpp), decompressed here with
// the browser's DecompressionStream. Nothing is fetched.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { LineMaterial } from 'three/addons/lines/LineMaterial.js';
import { LineSegments2 } from 'three/addons/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/addons/lines/LineSegmentsGeometry.js';
import { coolWarm, heatRange } from './colours.js';

const TYPE_COLOURS = { fracture: [232, 98, 52], original: [150, 178, 198] };
const UNASSIGNED = [64, 64, 64];
// Colours pass through as they are (sRGB in, sRGB out, lit in between),
// as on the PNG sheet, so that the faces have the PLY's colours.
THREE.ColorManagement.enabled = false;

const KIND_LABELS = { outline: 'outline (original | fracture)', fracture_ridge: 'fracture ridge', crease: 'crease' };

function base64Bytes(text) {
  const clean = text.replace(/\s+/g, '');
  if (Uint8Array.fromBase64) return Uint8Array.fromBase64(clean);
  const binary = atob(clean);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

async function inflate(bytes) {
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate'));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

// Arrays are stored byte-planar (all first bytes, then all second bytes, …),
// which lets deflate find the runs of small deltas.
function planes32(bytes, offset, count) {
  const out = new Uint32Array(count);
  const b0 = offset, b1 = offset + count, b2 = offset + 2 * count, b3 = offset + 3 * count;
  for (let i = 0; i < count; ++i)
    out[i] = (bytes[b0 + i] | (bytes[b1 + i] << 8) | (bytes[b2 + i] << 16) | (bytes[b3 + i] << 24)) >>> 0;
  return out;
}
const unzigzag = (z) => (z >>> 1) ^ -(z & 1);

function decode(meta, bytes) {
  const n = meta.vertices, m = meta.triangles, b = meta.buffers;
  // Positions: per axis, uint16 deltas along the vertex order, two byte planes.
  const positions = new Float32Array(3 * n);
  for (let axis = 0; axis < 3; ++axis) {
    const lo = b.positions + 2 * axis * n, hi = lo + n;
    const origin = meta.box.lo[axis], step = meta.box.step[axis];
    let q = 0;
    for (let i = 0; i < n; ++i) {
      q = (q + (bytes[lo + i] | (bytes[hi + i] << 8))) & 0xffff;
      positions[3 * i + axis] = origin + q * step;
    }
  }
  // Triangles: first corner as a delta from the previous triangle's, the
  // other two relative to it, all zigzag.
  const first = planes32(bytes, b.triangles, m), second = planes32(bytes, b.triangles + 4 * m, m),
    third = planes32(bytes, b.triangles + 8 * m, m);
  const index = new Uint32Array(3 * m);
  let a = 0;
  for (let t = 0; t < m; ++t) {
    a += unzigzag(first[t]);
    index[3 * t] = a;
    index[3 * t + 1] = a + unzigzag(second[t]);
    index[3 * t + 2] = a + unzigzag(third[t]);
  }
  const faceOf = new Int32Array(planes32(bytes, b.faces, n).buffer);
  for (let i = 0; i < n; ++i) faceOf[i] -= 1;
  const roughness = bytes.subarray(b.roughness, b.roughness + n);
  const L = meta.lines.length;
  const counts = planes32(bytes, b.line_counts, L);
  let total = 0;
  for (let l = 0; l < L; ++l) total += counts[l];
  const deltas = planes32(bytes, b.line_vertices, total);
  const lines = [];
  let k = 0;
  for (let l = 0; l < L; ++l) {
    const vs = new Uint32Array(counts[l]);
    let v = 0;
    for (let i = 0; i < counts[l]; ++i) vs[i] = v += unzigzag(deltas[k++]);
    lines.push(vs);
  }
  return { positions, index, faceOf, roughness, lines };
}

function el(id) {
  return document.getElementById(id);
}

function text(tag, content, className) {
  const node = document.createElement(tag);
  node.textContent = content;
  if (className) node.className = className;
  return node;
}

const fmt = (x, digits = 3) => (typeof x === 'number' ? Number(x.toPrecision(digits)).toString() : String(x));
const thousands = (x) => x.toLocaleString('en-US');

// Milliseconds from the start of the script to each step, for the tests.
const timings = {};
const start = performance.now();
timings.script_start = Math.round(start);
const mark = (step) => (timings[step] = Math.round(performance.now() - start));

async function main() {
  const meta = JSON.parse(el('sherd-meta').textContent);
  const report = meta.report;
  el('title').textContent = meta.name;
  document.title = `${meta.name} — sherd`;
  const s = report.summary;
  el('summary').textContent = `${thousands(meta.vertices)} vertices, ${thousands(meta.triangles)} triangles; ` +
    `${s.faces} faces (${s.fracture_faces} fracture, ${s.original_faces} original); ${s.edge_lines} edge lines; ` +
    `fracture share ${fmt(100 * meta.fracture_area_share)} % of the area`;
  for (const w of report.warnings) el('warnings').append(text('div', `⚠ ${w}`, 'warning'));
  const r = meta.roughness;
  const thresholdLines = [
    `Faces judged by the ${r.measure}: ${r.symbol} = ${fmt(r.threshold)} ` +
      `(${r.automatic ? `automatic, separability ${fmt(r.separability, 2)}` : 'given'})${r.weak ? ' — weak split' : ''}`,
    `τ = ${fmt(report.parameters.tau)}`,
  ];
  if (report.fit_threshold) thresholdLines.push(`ϖ on e_k,r (cylinder rule) = ${fmt(report.roughness_threshold.value)}`);
  for (const line of thresholdLines) el('thresholds').append(text('div', line));

  const packed = base64Bytes(el('sherd-data').textContent);
  mark('base64');
  const bytes = await inflate(packed);
  mark('inflate');
  const data = decode(meta, bytes);
  mark('decode');
  const n = meta.vertices;

  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(data.positions, 3));
  geometry.setIndex(new THREE.BufferAttribute(data.index, 1));
  geometry.computeVertexNormals();
  geometry.computeBoundingSphere();
  mark('normals');
  const colours = new Uint8Array(3 * n);
  const colourAttribute = new THREE.BufferAttribute(colours, 3, true);
  geometry.setAttribute('color', colourAttribute);
  const material = new THREE.MeshLambertMaterial({
    vertexColors: true, side: THREE.DoubleSide, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
  });
  const mesh = new THREE.Mesh(geometry, material);

  let mode = 'faces';
  let selected = -1;
  const heat = heatRange(r);
  function paint() {
    const faces = meta.faces;
    for (let v = 0; v < n; ++v) {
      const f = data.faceOf[v];
      let c;
      if (mode === 'roughness') c = coolWarm((data.roughness[v] / 255) * (r.q_hi - r.q_lo) + r.q_lo, heat);
      else if (f < 0) c = UNASSIGNED;
      else if (mode === 'types') c = TYPE_COLOURS[faces[f].type];
      else c = faces[f].colour;
      let k = 1;
      if (selected >= 0) k = f === selected ? 1.25 : 0.55;
      colours[3 * v] = Math.min(255, c[0] * k);
      colours[3 * v + 1] = Math.min(255, c[1] * k);
      colours[3 * v + 2] = Math.min(255, c[2] * k);
    }
    colourAttribute.needsUpdate = true;
    el('heat').hidden = mode !== 'roughness';
  }
  el('heat-scale').style.background = `linear-gradient(to right, ${[0, 0.25, 0.5, 0.75, 1]
    .map((u) => `rgb(${coolWarm(heat.lo + u * (heat.hi - heat.lo), heat).join(',')})`).join(', ')})`;
  el('heat-lo').textContent = fmt(10 ** heat.lo, 2);
  el('heat-mid').textContent = `${r.symbol} ${fmt(r.threshold)}`;
  el('heat-hi').textContent = fmt(10 ** heat.hi, 2);

  // Edge lines, one object per kind.
  const lineGroups = {};
  const lineMaterials = [];
  for (const kind of Object.keys(KIND_LABELS)) {
    const points = [];
    meta.lines.forEach((line, l) => {
      if (line.kind !== kind) return;
      const vs = data.lines[l];
      for (let i = 1; i < vs.length; ++i) {
        const a = vs[i - 1], b = vs[i];
        points.push(data.positions[3 * a], data.positions[3 * a + 1], data.positions[3 * a + 2],
          data.positions[3 * b], data.positions[3 * b + 1], data.positions[3 * b + 2]);
      }
    });
    // Lines two pixels wide (WebGL's own lines are one pixel at most).
    const g = new LineSegmentsGeometry();
    g.setPositions(new Float32Array(points));
    const [cr, cg, cb] = meta.line_colours[kind];
    const lineMaterial = new LineMaterial({ color: new THREE.Color(cr / 255, cg / 255, cb / 255), linewidth: 2 });
    lineMaterials.push(lineMaterial);
    const object = new LineSegments2(g, lineMaterial);
    object.renderOrder = 1;
    lineGroups[kind] = object;
    const count = meta.lines.filter((line) => line.kind === kind).length;
    const label = document.createElement('label');
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.checked = true;
    box.dataset.kind = kind;
    box.addEventListener('change', () => {
      object.visible = box.checked;
      render();
    });
    const swatch = text('span', '', 'swatch');
    swatch.style.background = `rgb(${cr},${cg},${cb})`;
    label.append(box, swatch, ` ${KIND_LABELS[kind]} (${count})`);
    el('lines').append(label);
  }

  // Scene, camera, lights: a headlight from the upper left, as on the sheet.
  const container = el('view');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  renderer.outputColorSpace = THREE.LinearSRGBColorSpace;
  renderer.setClearColor(0x2c3037);
  container.append(renderer.domElement);
  const scene = new THREE.Scene();
  scene.add(mesh);
  for (const kind of Object.keys(lineGroups)) scene.add(lineGroups[kind]);
  const sphere = geometry.boundingSphere;
  const camera = new THREE.PerspectiveCamera(30, 1, sphere.radius / 100, sphere.radius * 100);
  scene.add(camera);
  // As on the sheet: 0.4 ambient + 0.6 from the upper left in front (three's
  // Lambert divides by π).
  scene.add(new THREE.AmbientLight(0xffffff, 0.4 * Math.PI));
  const light = new THREE.DirectionalLight(0xffffff, 0.6 * Math.PI);
  light.position.set(-0.35, 0.5, 1);
  light.target.position.set(0, 0, 0);
  camera.add(light, light.target);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.screenSpacePanning = true;
  const [fx, fy, fz] = meta.view.towards, [ux, uy, uz] = meta.view.up;
  function resetView() {
    const distance = sphere.radius / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2)) * 1.05;
    controls.target.copy(sphere.center);
    camera.up.set(ux, uy, uz);
    camera.position.copy(sphere.center).add(new THREE.Vector3(fx, fy, fz).multiplyScalar(distance));
    camera.lookAt(sphere.center);
    controls.update();
  }

  let drawn = false;
  function render() {
    renderer.render(scene, camera);
    if (!drawn) {
      drawn = true;
      mark('drawn');
      el('status').remove();
      window.sherdViewer.drawn = true;
    }
  }
  function resize() {
    const w = container.clientWidth, h = container.clientHeight;
    renderer.setSize(w, h, false);
    for (const m of lineMaterials) m.resolution.set(w, h);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
    render();
  }
  controls.addEventListener('change', render);
  window.addEventListener('resize', resize);
  el('reset').addEventListener('click', () => {
    resetView();
    render();
  });
  for (const radio of document.querySelectorAll('input[name=mode]'))
    radio.addEventListener('change', () => {
      mode = radio.value;
      paint();
      render();
    });

  // A click (not a drag) picks the face under the pointer.
  const raycaster = new THREE.Raycaster();
  let down = null;
  renderer.domElement.addEventListener('pointerdown', (e) => (down = [e.clientX, e.clientY]));
  renderer.domElement.addEventListener('pointerup', (e) => {
    if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4) return;
    const rect = renderer.domElement.getBoundingClientRect();
    const pointer = new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1,
      -((e.clientY - rect.top) / rect.height) * 2 + 1);
    raycaster.setFromCamera(pointer, camera);
    const hit = raycaster.intersectObject(mesh, false)[0];
    selectFace(hit ? faceAt(hit) : -1);
  });
  function faceAt(hit) {
    let best = -1, bestDistance = Infinity;
    for (const v of [hit.face.a, hit.face.b, hit.face.c]) {
      const d = hit.point.distanceToSquared(new THREE.Vector3().fromArray(data.positions, 3 * v));
      if (data.faceOf[v] >= 0 && d < bestDistance) (best = data.faceOf[v]), (bestDistance = d);
    }
    return best;
  }
  function selectFace(f) {
    selected = f;
    const panel = el('face');
    panel.replaceChildren();
    panel.className = f < 0 ? 'dim' : '';
    if (f < 0) panel.textContent = 'Click a face to see its descriptors.';
    else {
      const d = meta.faces[f];
      const rows = [
        ['face', `${d.id} (${d.type})`],
        ['vertices', thousands(d.vertices)],
        ['area', fmt(d.area, 4)],
        ['mean normal', d.normal.map((x) => x.toFixed(3)).join(', ')],
        [`${r.measure}, median`, `${fmt(d.judged_median)} (${r.symbol} ${fmt(r.threshold)})`],
        ['mean e_k,r', fmt(d.mean_roughness)],
        ['boundary length', fmt(d.boundary_length, 4)],
        ['neighbours', d.neighbours.join(', ') || '—'],
      ];
      const table = document.createElement('table');
      for (const [k, v] of rows) {
        const tr = document.createElement('tr');
        tr.append(text('td', k), text('td', v));
        table.append(tr);
      }
      panel.append(table);
    }
    paint();
    render();
  }

  window.sherdViewer = {
    drawn: false,
    timings,
    setMode(m) {
      document.querySelector(`input[name=mode][value=${m}]`).click();
    },
    selectFace,
    faces: meta.faces.length,
  };
  paint();
  resetView();
  resize();
}

main().catch((error) => {
  const status = el('status');
  if (status) status.textContent = `Cannot show the mesh: ${error.message}`;
  window.sherdViewer = { drawn: false, error: String(error) };
  throw error;
});
