// three.js scene of a model: inertial axes, points, particles as spheres,
// bodies as inertia-equivalent boxes with body axes, from-chain lines, fixed
// points, contact planes, flashes at impacts. Poses are set from kanedyn's
// samples as they are (see model.js sampleIndex).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { bounds, chainSegments } from './model.js';

export const COLORS = {
  background: 0xf4f5f7,
  point: 0x3b4252,
  fixed: 0x7a7a7a,
  particle: 0x2e86de,
  body: 0xe0701a, // the bodies' colour the browser test looks for
  chain: 0x222831,
  plane: 0x8fbc8f,
  flash: 0xffd400,
  before: 0x2e86de,
  after: 0xd63031,
  impulse: 0x20a040,
  torque: 0x8e44ad,
  target: 0x999999,
};

const FLASH_SECONDS = 0.5;

export class SceneView {
  constructor(container, doc, { extent } = {}) {
    this.doc = doc;
    this.container = container;
    this.box = bounds(doc);
    this.extent = extent ?? this.box.extent;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(COLORS.background);
    container.append(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.AmbientLight(0xffffff, 1.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.8);
    sun.position.set(1, 2, 3);
    this.scene.add(sun);
    this.root = new THREE.Group();
    this.scene.add(this.root);
    const up = new THREE.Vector3(...doc.model.view.up).normalize();
    this.camera = new THREE.PerspectiveCamera(35, 1, this.extent * 1e-3, this.extent * 100);
    this.camera.up.copy(up);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.render());
    this.flashes = [];
    this.pointObjects = new Map();
    this.bodyObjects = new Map();
    this.chainLines = [];
    this.resize();
    new ResizeObserver(() => { this.resize(); this.render(); }).observe(container);
  }

  // Front view for planar models (looking along -z, the model plane is x-y);
  // otherwise an oblique view with the model's up axis up.
  frame(center = this.box.center, extent = this.extent) {
    const c = new THREE.Vector3(...center);
    const d = extent * 3;
    const dir = this.doc.model.view.planar ? new THREE.Vector3(0, 0, 1) : obliqueDirection(this.camera.up);
    this.camera.position.copy(c).addScaledVector(dir, d);
    this.controls.target.copy(c);
    this.camera.lookAt(c);
    this.controls.update();
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth), h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  render() {
    this.renderer.render(this.scene, this.camera);
  }

  // Everything of the model under `parent` (a Group; the attitude page places
  // one per controller).
  addModel(parent = this.root) {
    const { model } = this.doc;
    const s = this.extent;
    parent.add(axes(s * 0.25, 1));
    const pointGeom = new THREE.SphereGeometry(s * 0.012, 12, 8);
    const fixedGeom = new THREE.BoxGeometry(s * 0.03, s * 0.03, s * 0.03);
    for (const p of model.points) {
      let mesh;
      if (p.particle) mesh = new THREE.Mesh(new THREE.SphereGeometry(p.particle.radius, 24, 16), mat(COLORS.particle));
      else if (p.fixed) mesh = new THREE.Mesh(fixedGeom, mat(COLORS.fixed));
      else mesh = new THREE.Mesh(pointGeom, mat(COLORS.point));
      mesh.name = `point:${p.name}`;
      parent.add(mesh);
      this.pointObjects.set(p.name, mesh);
    }
    for (const [a, b] of chainSegments(model)) {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(6), 3));
      const line = new THREE.Line(g, new THREE.LineBasicMaterial({ color: COLORS.chain }));
      line.frustumCulled = false;
      parent.add(line);
      this.chainLines.push({ a, b, line });
    }
    for (const b of model.bodies) {
      const g = new THREE.Group();
      g.name = `body:${b.name}`;
      g.matrixAutoUpdate = false;
      const [x, y, z] = b.size.map((v) => Math.max(v, s * 0.004));
      g.add(new THREE.Mesh(new THREE.BoxGeometry(x, y, z), mat(COLORS.body)));
      g.add(axes(Math.max(x, y, z) * 0.8 + s * 0.05, 1));
      parent.add(g);
      this.bodyObjects.set(b.name, { group: g, center: b.center, R: this.doc.bodyR.get(b.name) });
    }
    for (const c of model.contacts) parent.add(contactPlane(c, s));
  }

  // Pose every object at sample i, from kanedyn's positions and R_NB.
  setSample(i) {
    this.sample = i;
    for (const [name, mesh] of this.pointObjects) {
      const a = this.doc.pointPos.get(name);
      mesh.position.set(a[3 * i], a[3 * i + 1], a[3 * i + 2]);
    }
    for (const { a, b, line } of this.chainLines) {
      const pa = this.doc.pointPos.get(a), pb = this.doc.pointPos.get(b);
      const arr = line.geometry.attributes.position.array;
      arr.set([pa[3 * i], pa[3 * i + 1], pa[3 * i + 2], pb[3 * i], pb[3 * i + 1], pb[3 * i + 2]]);
      line.geometry.attributes.position.needsUpdate = true;
    }
    for (const { group, center, R } of this.bodyObjects.values())
      setPose(group, R, 9 * i, this.doc.pointPos.get(center), 3 * i);
  }

  flash(position) {
    const m = new THREE.Mesh(new THREE.SphereGeometry(this.extent * 0.05, 16, 12),
      new THREE.MeshBasicMaterial({ color: COLORS.flash, transparent: true, opacity: 0.9, depthTest: false }));
    m.position.set(...position);
    m.renderOrder = 10;
    this.scene.add(m);
    this.flashes.push({ mesh: m, age: 0 });
  }

  // Fade flashes by wall time; true while some are still visible.
  ageFlashes(wallSeconds) {
    for (const f of this.flashes) {
      f.age += wallSeconds;
      const k = Math.max(0, 1 - f.age / FLASH_SECONDS);
      f.mesh.material.opacity = 0.9 * k;
      f.mesh.scale.setScalar(1 + 1.5 * (1 - k));
    }
    for (const f of this.flashes.filter((f) => f.age >= FLASH_SECONDS)) {
      this.scene.remove(f.mesh);
      f.mesh.geometry.dispose();
      f.mesh.material.dispose();
    }
    this.flashes = this.flashes.filter((f) => f.age < FLASH_SECONDS);
    return this.flashes.length > 0;
  }

  worldPosition(object) {
    object.updateWorldMatrix(true, false);
    const v = new THREE.Vector3().setFromMatrixPosition(object.matrixWorld);
    return [v.x, v.y, v.z];
  }

  // CSS-pixel position of an object's origin in the canvas.
  screenPosition(object) {
    const v = new THREE.Vector3(...this.worldPosition(object)).project(this.camera);
    const r = this.renderer.domElement.getBoundingClientRect();
    return [r.left + (v.x + 1) / 2 * r.width, r.top + (1 - v.y) / 2 * r.height];
  }
}

// Pose a group with matrixAutoUpdate = false: rotation R (row-major, at
// offset r) and translation p (at offset o), copied without conversion.
export function setPose(group, R, r, p, o) {
  group.matrix.set(
    R[r], R[r + 1], R[r + 2], p[o],
    R[r + 3], R[r + 4], R[r + 5], p[o + 1],
    R[r + 6], R[r + 7], R[r + 8], p[o + 2],
    0, 0, 0, 1);
  group.matrixWorldNeedsUpdate = true;
}

export function mat(color, extra = {}) {
  return new THREE.MeshLambertMaterial({ color, ...extra });
}

// x red, y green, z blue.
export function axes(length, opacity) {
  const a = new THREE.AxesHelper(length);
  a.material.transparent = opacity < 1;
  a.material.opacity = opacity;
  return a;
}

export function arrow(from, vec, color, scale) {
  const v = new THREE.Vector3(...vec).multiplyScalar(scale);
  const len = v.length();
  const dir = len > 0 ? v.clone().normalize() : new THREE.Vector3(1, 0, 0);
  const a = new THREE.ArrowHelper(dir, new THREE.Vector3(...from), Math.max(len, 1e-9), color, Math.min(len * 0.3, scale * 0.2 + len * 0.2), Math.min(len * 0.15, scale * 0.1 + len * 0.1));
  a.visible = len > 0;
  return a;
}

function contactPlane(c, extent) {
  const size = extent * 1.2;
  const m = new THREE.Mesh(new THREE.PlaneGeometry(size, size),
    new THREE.MeshBasicMaterial({ color: COLORS.plane, transparent: true, opacity: 0.35, side: THREE.DoubleSide, depthWrite: false }));
  m.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), new THREE.Vector3(...c.plane.normal));
  m.position.set(...c.plane.point);
  m.name = `contact:${c.name}`;
  const edge = new THREE.LineSegments(new THREE.EdgesGeometry(m.geometry), new THREE.LineBasicMaterial({ color: COLORS.plane }));
  m.add(edge);
  return m;
}

function obliqueDirection(up) {
  // A view from the side with some elevation: pick the horizontal axes as the
  // two coordinate axes least aligned with `up`.
  const u = up.clone().normalize();
  const side = Math.abs(u.x) < 0.9 ? new THREE.Vector3(1, 0, 0) : new THREE.Vector3(0, 1, 0);
  const h1 = side.sub(u.clone().multiplyScalar(side.dot(u))).normalize();
  const h2 = new THREE.Vector3().crossVectors(u, h1);
  return h1.multiplyScalar(0.8).add(h2.multiplyScalar(-1.0)).add(u.clone().multiplyScalar(0.6)).normalize();
}
