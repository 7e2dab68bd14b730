// The report's interactive 3D view. cranio writes the surfaces, their colour
// maps and the palettes into <script id="cranio-data" type="application/json">;
// this script (bundled with three.js into the cranio binary at build time)
// draws them. Surfaces are in the head frame: +x the patient's left,
// +y superior, +z anterior, millimetres. Nothing is fetched: the page works
// offline, from a file, an e-mail attachment or a USB stick.
import {
  AmbientLight,
  BufferAttribute,
  BufferGeometry,
  CanvasTexture,
  Color,
  DirectionalLight,
  DoubleSide,
  Mesh,
  MeshLambertMaterial,
  OrthographicCamera,
  Scene,
  Sprite,
  SpriteMaterial,
  SRGBColorSpace,
  Texture,
  Vector3,
  WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const BACKGROUND = 0xffffff;
const NAN_RGB = [0.63, 0.63, 0.63]; // not measured: neutral grey, as in the static pictures
const NAN_CODE = 65535; // the quantised value that stands for NaN
// Camera directions (from the head centre towards the camera) and up vectors.
const VIEWS = {
  front: { dir: [0, 0, 1], up: [0, 1, 0] },
  back: { dir: [0, 0, -1], up: [0, 1, 0] },
  left: { dir: [1, 0, 0], up: [0, 1, 0] },
  right: { dir: [-1, 0, 0], up: [0, 1, 0] },
  top: { dir: [0, 1, 0], up: [0, 0, 1] },
};

function decode(b64, Type) {
  const text = atob(b64);
  const bytes = new Uint8Array(text.length);
  for (let i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
  return new Type(bytes.buffer);
}

function lut(hex) {
  const out = new Float32Array(hex.length / 2);
  for (let i = 0; i < out.length; ++i) out[i] = parseInt(hex.substr(2 * i, 2), 16) / 255;
  return out;
}

function textSprite(text) {
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = 64;
  const g = canvas.getContext('2d');
  g.font = 'bold 44px sans-serif';
  g.textAlign = 'center';
  g.textBaseline = 'middle';
  g.lineWidth = 6;
  g.strokeStyle = '#ffffff';
  g.strokeText(text, 32, 34);
  g.fillStyle = '#000000';
  g.fillText(text, 32, 34);
  const sprite = new Sprite(new SpriteMaterial({ map: new CanvasTexture(canvas), depthTest: true }));
  sprite.name = text;
  return sprite;
}

class Surface {
  constructor(spec) {
    this.key = spec.key;
    this.label = spec.label;
    const positions = decode(spec.positions, Float32Array);
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new BufferAttribute(positions, 3));
    geometry.setIndex(new BufferAttribute(decode(spec.faces, Uint32Array), 1));
    geometry.computeVertexNormals();
    geometry.computeBoundingBox();
    this.count = positions.length / 3;
    this.colours = new Float32Array(positions.length);
    geometry.setAttribute('color', new BufferAttribute(this.colours, 3));
    this.geometry = geometry;
    this.maps = {};
    for (const m of spec.maps) this.maps[m.key] = { ...m, codes: decode(m.values, Uint16Array) };
    if (spec.texture) {
      const rgb = decode(spec.texture, Uint8Array);
      this.maps.texture = { key: 'texture', title: 'texture colour of the scan', unit: '', kind: 'rgb', rgb };
    }
    this.colourMaterial = new MeshLambertMaterial({ vertexColors: true, side: DoubleSide });
    if (spec.photo) {
      // The capture's photograph at its own resolution, mapped by the
      // scan's texture coordinates.
      geometry.setAttribute('uv', new BufferAttribute(decode(spec.photo.uv, Float32Array), 2));
      const image = new Image();
      const texture = new Texture(image);
      texture.colorSpace = SRGBColorSpace;
      image.onload = () => {
        texture.needsUpdate = true;
        this.photoReady = true;
        if (this.onPhoto) this.onPhoto();
      };
      image.src = spec.photo.image;
      this.photoMaterial = new MeshLambertMaterial({ map: texture, side: DoubleSide });
      this.maps.photo = { key: 'photo', title: 'as photographed', unit: '', kind: 'photo' };
    }
    this.scene = new Scene();
    this.scene.background = new Color(BACKGROUND);
    this.mesh = new Mesh(geometry, this.colourMaterial);
    this.scene.add(this.mesh);
    this.scene.add(new AmbientLight(0xffffff, 0.35));
    this.light = new DirectionalLight(0xffffff, 2.6);
    this.scene.add(this.light);
    this.scene.add(this.light.target);
    // The patient's left (+x) and right, beside the head.
    const box = geometry.boundingBox;
    const c = box.getCenter(new Vector3());
    const size = box.getSize(new Vector3());
    const gap = 0.14 * Math.max(size.x, size.y, size.z);
    this.labels = [];
    for (const [text, x] of [['L', box.max.x + gap], ['R', box.min.x - gap]]) {
      const s = textSprite(text);
      s.position.set(x, c.y, c.z);
      s.scale.setScalar(gap * 1.1);
      this.scene.add(s);
      this.labels.push(s);
    }
  }

  // Colours the vertices by map `key` through `tables` (this palette's
  // sequential and diverging tables); grey where the map is absent.
  paint(key, tables) {
    const m = this.maps[key];
    this.mesh.material = m && m.kind === 'photo' ? this.photoMaterial : this.colourMaterial;
    if (m && m.kind === 'photo') return;
    const out = this.colours;
    for (let v = 0; v < this.count; ++v) {
      let r = NAN_RGB[0], g = NAN_RGB[1], b = NAN_RGB[2];
      if (m && m.kind === 'rgb') {
        r = m.rgb[3 * v] / 255;
        g = m.rgb[3 * v + 1] / 255;
        b = m.rgb[3 * v + 2] / 255;
      } else if (m && m.codes[v] !== NAN_CODE) {
        const table = tables[m.kind];
        const i = 3 * Math.round((m.codes[v] / 65534) * (table.length / 3 - 1));
        r = table[i];
        g = table[i + 1];
        b = table[i + 2];
      }
      out[3 * v] = r;
      out[3 * v + 1] = g;
      out[3 * v + 2] = b;
    }
    this.geometry.attributes.color.needsUpdate = true;
  }
}

class Viewer {
  constructor(root, data) {
    this.root = root;
    this.data = data;
    this.palettes = {};
    for (const [name, p] of Object.entries(data.palettes))
      this.palettes[name] = { sequential: lut(p.sequential), diverging: lut(p.diverging) };
    this.palette = data.palette;
    this.surfaces = data.surfaces.map((s) => new Surface(s));
    for (const s of this.surfaces) s.onPhoto = () => this.render();
    this.mode = this.surfaces.length > 1 && data.side_by_side ? 'side' : this.surfaces[0].key;
    this.canvasHost = root.querySelector('.viewer-canvas');
    this.renderer = new WebGLRenderer({ antialias: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.canvasHost.appendChild(this.renderer.domElement);
    this.camera = new OrthographicCamera(-1, 1, 1, -1, 0.1, 10000);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.render());
    this.bounds();
    this.controlsUi();
    this.setMap(data.default_map);
    this.setView('front');
    window.addEventListener('resize', () => this.resize());
    this.resize();
  }

  bounds() {
    const box = this.surfaces[0].geometry.boundingBox.clone();
    for (const s of this.surfaces) box.union(s.geometry.boundingBox);
    this.centre = box.getCenter(new Vector3());
    this.radius = 0.5 * box.getSize(new Vector3()).length();
  }

  // Every map any surface has, in the order they come.
  mapKeys() {
    const keys = [];
    for (const s of this.surfaces) for (const k of Object.keys(s.maps)) if (!keys.includes(k)) keys.push(k);
    return keys;
  }

  controlsUi() {
    const mapSelect = this.root.querySelector('select.map');
    for (const key of this.mapKeys()) {
      const owner = this.surfaces.find((s) => s.maps[key]);
      const option = document.createElement('option');
      option.value = key;
      const on = this.surfaces.filter((s) => s.maps[key]).map((s) => s.key);
      option.textContent = owner.maps[key].title + (on.length < this.surfaces.length ? ` (on ${on.join(', ')})` : '');
      mapSelect.appendChild(option);
    }
    mapSelect.addEventListener('change', () => this.setMap(mapSelect.value));
    const modeSelect = this.root.querySelector('select.mode');
    const modes = this.surfaces.map((s) => [s.key, s.label]);
    if (this.surfaces.length > 1) modes.push(['side', 'side by side']);
    for (const [value, text] of modes) {
      const option = document.createElement('option');
      option.value = value;
      option.textContent = text;
      modeSelect.appendChild(option);
    }
    modeSelect.value = this.mode;
    modeSelect.addEventListener('change', () => this.setMode(modeSelect.value));
    const paletteSelect = this.root.querySelector('select.palette');
    paletteSelect.value = this.palette;
    paletteSelect.addEventListener('change', () => this.setPalette(paletteSelect.value));
    for (const button of this.root.querySelectorAll('button[data-view]'))
      button.addEventListener('click', () => this.setView(button.dataset.view));
  }

  setMap(key) {
    this.map = key;
    this.root.querySelector('select.map').value = key;
    const tables = this.palettes[this.palette];
    for (const s of this.surfaces) s.paint(key, tables);
    this.colourBar();
    this.render();
  }

  setPalette(name) {
    this.palette = name;
    document.body.classList.toggle('palette-cb', name === 'colour_blind_safe');
    this.setMap(this.map);
  }

  setMode(mode) {
    this.mode = mode;
    this.root.querySelector('select.mode').value = mode;
    this.resize();
  }

  setView(name) {
    const v = VIEWS[name];
    const dir = new Vector3(...v.dir);
    this.camera.position.copy(this.centre).addScaledVector(dir, 4 * this.radius);
    this.camera.up.set(...v.up);
    this.camera.zoom = 1;
    this.camera.near = 0.1;
    this.camera.far = 10 * this.radius;
    this.controls.target.copy(this.centre);
    this.camera.lookAt(this.centre);
    this.view = name;
    this.frustum();
    this.controls.update();
    this.render();
  }

  visible() {
    return this.mode === 'side' ? this.surfaces : this.surfaces.filter((s) => s.key === this.mode);
  }

  frustum() {
    const w = this.canvasHost.clientWidth || 640;
    const h = this.canvasHost.clientHeight || 480;
    const aspect = w / this.visible().length / h;
    const half = 0.75 * this.radius;
    this.camera.left = -half * Math.max(aspect, 1);
    this.camera.right = half * Math.max(aspect, 1);
    this.camera.top = half / Math.min(aspect, 1);
    this.camera.bottom = -half / Math.min(aspect, 1);
    this.camera.updateProjectionMatrix();
  }

  resize() {
    const w = this.canvasHost.clientWidth || 640;
    const h = this.canvasHost.clientHeight || 480;
    this.renderer.setSize(w, h);
    this.frustum();
    this.render();
  }

  render() {
    const r = this.renderer;
    const size = r.getSize(new Vector3());
    const shown = this.visible();
    const w = size.x / shown.length;
    r.setScissorTest(true);
    shown.forEach((s, i) => {
      // A head light: from the camera, a little above.
      s.light.position.copy(this.camera.position).addScaledVector(this.camera.up, this.radius);
      s.light.target.position.copy(this.controls.target);
      r.setViewport(i * w, 0, w, size.y);
      r.setScissor(i * w, 0, w, size.y);
      r.render(s.scene, this.camera);
    });
    r.setScissorTest(false);
    const labels = this.root.querySelector('.viewer-labels');
    labels.innerHTML = '';
    for (const s of shown) {
      const span = document.createElement('span');
      span.textContent = s.label + (s.maps[this.map] ? '' : ' (this map is not on it: grey)');
      labels.appendChild(span);
    }
  }

  colourBar() {
    const owner = this.surfaces.find((s) => s.maps[this.map]);
    const bar = this.root.querySelector('.colour-bar');
    const m = owner && owner.maps[this.map];
    const canvas = bar.querySelector('canvas');
    const g = canvas.getContext('2d');
    g.clearRect(0, 0, canvas.width, canvas.height);
    const title = bar.querySelector('.bar-title');
    const lo = bar.querySelector('.bar-lo');
    const hi = bar.querySelector('.bar-hi');
    if (!m || m.kind === 'rgb' || m.kind === 'photo') {
      title.textContent = m ? m.title : '';
      lo.textContent = hi.textContent = '';
      return;
    }
    const table = this.palettes[this.palette][m.kind];
    const n = table.length / 3;
    for (let x = 0; x < canvas.width; ++x) {
      const i = 3 * Math.round((x / (canvas.width - 1)) * (n - 1));
      g.fillStyle = `rgb(${255 * table[i]},${255 * table[i + 1]},${255 * table[i + 2]})`;
      g.fillRect(x, 0, 1, canvas.height);
    }
    const unit = m.unit ? ` ${m.unit}` : '';
    title.textContent = m.title + (m.unit ? ` (${m.unit})` : ' (dimensionless)');
    lo.textContent = `${+m.lo.toPrecision(3)}${unit} or less`;
    hi.textContent = `${+m.hi.toPrecision(3)}${unit} or more`;
  }

  // For the browser tests: the current image's statistics, read back from
  // the drawing buffer right after drawing it.
  // options.labels false: without the L / R marks (the head's silhouette alone).
  snapshot(options = {}) {
    const labels = options.labels !== false;
    for (const s of this.surfaces) for (const l of s.labels) l.visible = labels;
    this.render();
    const gl = this.renderer.getContext();
    const w = gl.drawingBufferWidth;
    const h = gl.drawingBufferHeight;
    const px = new Uint8Array(4 * w * h);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    let count = 0, sum = 0, red = 0, blue = 0, x0 = w, y0 = h, x1 = -1, y1 = -1;
    let hash = 2166136261;
    for (let y = 0; y < h; ++y)
      for (let x = 0; x < w; ++x) {
        const i = 4 * (y * w + x);
        hash = Math.imul(hash ^ (px[i] ^ (px[i + 1] << 8) ^ (px[i + 2] << 16)), 16777619) >>> 0;
        if (px[i] > 245 && px[i + 1] > 245 && px[i + 2] > 245) continue;
        ++count;
        sum += px[i] + px[i + 1] + px[i + 2];
        red += px[i];
        blue += px[i + 2];
        x0 = Math.min(x0, x);
        x1 = Math.max(x1, x);
        y0 = Math.min(y0, h - 1 - y);
        y1 = Math.max(y1, h - 1 - y);
      }
    for (const s of this.surfaces) for (const l of s.labels) l.visible = true;
    const avg = (x) => (count ? x / count : 0);
    return { width: w, height: h, covered: count / (w * h), box: [x0, y0, x1, y1], mean: avg(sum / 3), red: avg(red),
      blue: avg(blue), hash };
  }
}

// Still pictures for report.html's printed figures and the PNG files: cranio
// writes a page with <script id="cranio-stills"> (the views and size) and
// runs it in headless Chromium, which needs no X display; each surface (one
// map each) is drawn from every view with the L / R marks and a colour bar,
// and its PNG goes into <pre id="cranio-stills-out"> as "name base64" lines.
function colourBarStrip(g, x, y, w, h, table) {
  const n = table.length / 3;
  for (let k = 0; k < h; ++k) {
    const i = 3 * Math.round((1 - k / (h - 1)) * (n - 1));
    g.fillStyle = `rgb(${255 * table[i]},${255 * table[i + 1]},${255 * table[i + 2]})`;
    g.fillRect(x, y + k, w, 1);
  }
  g.strokeStyle = '#555555';
  g.strokeRect(x - 0.5, y - 0.5, w + 1, h + 1);
}

function barLabels(g, x, y, h, m) {
  g.fillStyle = '#000000';
  g.textAlign = 'left';
  g.textBaseline = 'middle';
  for (let k = 0; k <= 4; ++k) {
    const value = m.hi - (k / 4) * (m.hi - m.lo);
    g.fillText(`${+value.toPrecision(3)}`, x, y + (k / 4) * h);
  }
}

function stillOf(surface, view, palettes, palette, spec, renderer, camera) {
  const width = spec.width, height = spec.height;
  const barWidth = Math.round(0.2 * width);
  const box = surface.geometry.boundingBox;
  const centre = box.getCenter(new Vector3());
  const radius = 0.5 * box.getSize(new Vector3()).length();
  const v = VIEWS[view];
  camera.position.copy(centre).addScaledVector(new Vector3(...v.dir), 4 * radius);
  camera.up.set(...v.up);
  camera.near = 0.1;
  camera.far = 10 * radius;
  camera.lookAt(centre);
  const aspect = (width - barWidth) / height;
  const half = 0.85 * radius; // wider than the 3D view's 0.75: the L / R marks stay inside the picture
  camera.left = -half * Math.max(aspect, 1);
  camera.right = half * Math.max(aspect, 1);
  camera.top = half / Math.min(aspect, 1);
  camera.bottom = -half / Math.min(aspect, 1);
  camera.updateProjectionMatrix();
  surface.light.position.copy(camera.position).addScaledVector(camera.up, radius);
  surface.light.target.position.copy(centre);
  // Seen from a side, the L or R mark would sit on the head itself: the
  // view's name says which side it is.
  for (const l of surface.labels) l.visible = view !== 'left' && view !== 'right';
  renderer.setSize(width - barWidth, height, false);
  renderer.render(surface.scene, camera);
  const out = document.createElement('canvas');
  out.width = width;
  out.height = height;
  const g = out.getContext('2d');
  g.fillStyle = '#ffffff';
  g.fillRect(0, 0, width, height);
  g.drawImage(renderer.domElement, 0, 0);
  const m = Object.values(surface.maps)[0];
  if (m && m.kind !== 'rgb' && m.kind !== 'photo') {
    const fontPx = Math.max(10, Math.round(height / 40));
    g.font = `${fontPx}px sans-serif`;
    const barX = width - barWidth + Math.round(0.1 * barWidth), barY = Math.round(0.2 * height);
    const barH = Math.round(0.6 * height), stripW = Math.round(0.25 * barWidth);
    colourBarStrip(g, barX, barY, stripW, barH, palettes[palette][m.kind]);
    barLabels(g, barX + stripW + 4, barY, barH, m);
    g.textBaseline = 'bottom';
    g.fillText(m.title + (m.unit ? ` (${m.unit})` : ''), width - barWidth, barY - fontPx);
  }
  return out.toDataURL('image/png').slice('data:image/png;base64,'.length);
}

function renderStills() {
  const spec = JSON.parse(document.getElementById('cranio-stills').textContent);
  const data = JSON.parse(document.getElementById('cranio-data').textContent);
  const palettes = {};
  for (const [name, p] of Object.entries(data.palettes))
    palettes[name] = { sequential: lut(p.sequential), diverging: lut(p.diverging) };
  const renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  const camera = new OrthographicCamera(-1, 1, 1, -1, 0.1, 10000);
  const lines = [];
  for (const s of data.surfaces) {
    const surface = new Surface(s);
    surface.paint(Object.keys(surface.maps)[0], palettes[data.palette]);
    for (const view of spec.views)
      lines.push(`${surface.key}_${view} ${stillOf(surface, view, palettes, data.palette, spec, renderer, camera)}`);
  }
  document.getElementById('cranio-stills-out').textContent = lines.join('\n');
}

function start() {
  const root = document.getElementById('viewer');
  const status = root && root.querySelector('.viewer-status');
  try {
    const data = JSON.parse(document.getElementById('cranio-data').textContent);
    const viewer = new Viewer(root, data);
    window.cranioViewer = viewer;
    status.textContent = '';
    root.dataset.ready = 'true';
  } catch (e) {
    status.textContent = `The 3D view could not start (${e.message}); the static pictures below show the same maps.`;
    root.dataset.ready = 'failed';
    console.error('cranio viewer:', e);
  }
}

if (document.getElementById('cranio-stills')) {
  try {
    renderStills();
  } catch (e) {
    document.getElementById('cranio-stills-out').textContent = `failed ${e.message}`;
  }
} else if (document.getElementById('cranio-data')) start();
