// The 3D view: a three.js scene in the dataset's local frame (z up), orbit
// controls, render on demand, click picking through pickPoint, markers for
// picks and the results drawn over the points, with HTML labels that follow
// their anchor points.
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";
import type { Vec3 } from "../api/client";
import type { CameraView } from "./lod_loader";
import { layoutLabels, type LabelBox } from "./label_layout";
import { pickPoint, projectToScreen, type PickHit } from "./picking";
import type { PointLayer } from "./point_layer";

export const PICK_TOLERANCE_PX = 8;

interface Label {
  anchor: Vec3;
  element: HTMLElement;
}

// A component drawn over the points (bim_update): its axis or centre and
// section in the local frame.
export type Solid =
  | { kind: "cylinder"; start: Vec3; end: Vec3; radius: number }
  | { kind: "box"; start: Vec3; end: Vec3; width: number; height: number }  // width horizontal, height vertical
  | { kind: "sphere"; centre: Vec3; radius: number };

const SVG_NS = "http://www.w3.org/2000/svg";

export class Viewer {
  readonly renderer: THREE.WebGLRenderer;
  readonly scene = new THREE.Scene();
  readonly camera = new THREE.PerspectiveCamera(50, 1, 0.05, 5000);
  readonly controls: OrbitControls;
  private layer: PointLayer | null = null;
  private readonly markers = new THREE.Group();
  private readonly results = new THREE.Group();
  private readonly labels: Label[] = [];
  private readonly labelLayer: HTMLElement;
  private readonly leaders: SVGSVGElement;
  private readonly solids = new Map<string, THREE.Object3D[]>();  // by id: what a click selects
  private highlighted: string | null = null;
  private renderQueued = false;
  private down: { x: number; y: number } | null = null;
  picking = false;
  onPick: (hit: PickHit, local: Vec3) => void = () => {};
  onCameraChange: () => void = () => {};
  onRender: () => void = () => {};
  onSolidClick: (id: string | null) => void = () => {};

  constructor(private readonly container: HTMLElement) {
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.setClearColor(0x0f1318);
    container.appendChild(this.renderer.domElement);
    this.labelLayer = document.createElement("div");
    this.labelLayer.className = "label-layer";
    this.leaders = document.createElementNS(SVG_NS, "svg");
    this.leaders.setAttribute("class", "label-leaders");
    this.labelLayer.appendChild(this.leaders);
    container.appendChild(this.labelLayer);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = false;
    this.controls.screenSpacePanning = true;
    this.controls.addEventListener("change", () => {
      this.requestRender();
      this.onCameraChange();
    });
    this.scene.add(this.markers, this.results);
    this.scene.add(new THREE.HemisphereLight(0xdde8ff, 0x30343a, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.2);
    sun.position.set(1, -2, 3);
    this.scene.add(sun);
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
    const canvas = this.renderer.domElement;
    canvas.addEventListener("pointerdown", (e) => (this.down = { x: e.clientX, y: e.clientY }));
    canvas.addEventListener("pointerup", (e) => this.pointerUp(e));
  }

  private resize(): void {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.renderer.domElement.style.width = `${w}px`;
    this.renderer.domElement.style.height = `${h}px`;
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.requestRender();
    this.onCameraChange();
  }

  get size(): { width: number; height: number } {
    return { width: this.renderer.domElement.clientWidth, height: this.renderer.domElement.clientHeight };
  }

  setLayer(layer: PointLayer | null): void {
    if (this.layer) {
      this.scene.remove(this.layer.group);
      this.layer.dispose();
    }
    this.layer = layer;
    if (layer) this.scene.add(layer.group);
    this.requestRender();
  }

  // Looks at the box from the south-west, above, so a rack reads at once.
  frame(min: Vec3, max: Vec3): void {
    const c = new THREE.Vector3((min[0] + max[0]) / 2, (min[1] + max[1]) / 2, (min[2] + max[2]) / 2);
    const r = Math.max(0.5, new THREE.Vector3(max[0] - min[0], max[1] - min[1], max[2] - min[2]).length() / 2);
    const distance = r / Math.sin(THREE.MathUtils.degToRad(this.camera.fov / 2)) * 0.9;
    this.camera.position.copy(c).add(new THREE.Vector3(-0.45, -0.75, 0.48).normalize().multiplyScalar(distance));
    this.camera.near = Math.max(0.01, distance / 2000);
    this.camera.far = distance * 20;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(c);
    this.controls.update();
    this.requestRender();
  }

  setView(position: Vec3, target: Vec3): void {
    this.camera.position.set(...position);
    this.controls.target.set(...target);
    this.controls.update();
    this.requestRender();
  }

  requestRender(): void {
    if (this.renderQueued) return;
    this.renderQueued = true;
    const asked = performance.now();
    requestAnimationFrame(() => {
      this.renderQueued = false;
      // The browser holds animation frames back while the GPU (or a CPU
      // rasteriser) is still drawing earlier ones: this delay tells how
      // heavy the frames are.
      this.frameDelayMs = performance.now() - asked;
      this.renderNow();
    });
  }

  frameDelayMs = 0;

  renderNow(): void {
    this.renderer.render(this.scene, this.camera);
    this.placeLabels();
    this.onRender();
  }

  private viewProjection(): Float32Array {
    this.camera.updateMatrixWorld();
    const m = new THREE.Matrix4().multiplyMatrices(this.camera.projectionMatrix, this.camera.matrixWorldInverse);
    return Float32Array.from(m.elements);
  }

  // Screen position (CSS px, relative to the canvas) of a local point.
  project(local: Vec3): { x: number; y: number } | null {
    const { width, height } = this.size;
    return projectToScreen(this.viewProjection(), width, height, local);
  }

  private pointerUp(e: PointerEvent): void {
    const down = this.down;
    this.down = null;
    if (!this.layer || e.button !== 0 || !down) return;
    if (Math.hypot(e.clientX - down.x, e.clientY - down.y) > 4) return; // a drag orbits, not picks
    const rect = this.renderer.domElement.getBoundingClientRect();
    if (!this.picking) {
      if (this.solids.size) this.onSolidClick(this.solidAt(e.clientX - rect.left, e.clientY - rect.top));
      return;
    }
    const hit = this.pickAt(e.clientX - rect.left, e.clientY - rect.top);
    if (hit) this.onPick(hit, hit.local);
  }

  // The id of the nearest drawn component under a canvas position, or null.
  solidAt(x: number, y: number): string | null {
    const { width, height } = this.size;
    const ray = new THREE.Raycaster();
    ray.setFromCamera(new THREE.Vector2((x / width) * 2 - 1, 1 - (y / height) * 2), this.camera);
    const meshes: THREE.Object3D[] = [];
    for (const objects of this.solids.values()) meshes.push(...objects.filter((o) => (o as THREE.Mesh).isMesh));
    const hit = ray.intersectObjects(meshes, false)[0];
    return (hit?.object.userData.solidId as string | undefined) ?? null;
  }

  // A canvas position where a click selects the component `id` (a point of
  // its axis not covered by a nearer component), or null (tests click there).
  solidClickPoint(id: string): { x: number; y: number } | null {
    const mesh = this.solids.get(id)?.[0] as THREE.Mesh | undefined;
    if (!mesh) return null;
    mesh.updateMatrixWorld();
    mesh.geometry.computeBoundingBox();
    const box = mesh.geometry.boundingBox!;
    const { width, height } = this.size;
    for (let f = 0.5, k = 0; k < 40; k++, f = 0.5 + (k % 2 ? 1 : -1) * Math.ceil(k / 2) * 0.025) {
      const local = new THREE.Vector3(0, box.min.y + f * (box.max.y - box.min.y), 0);
      const p = mesh.localToWorld(local);
      const s = this.project([p.x, p.y, p.z]);
      if (s && s.x >= 0 && s.y >= 0 && s.x <= width && s.y <= height && this.solidAt(s.x, s.y) === id) return s;
    }
    return null;
  }

  pickAt(x: number, y: number): PickHit | null {
    if (!this.layer) return null;
    const { width, height } = this.size;
    return pickPoint(this.layer.pickables(), this.viewProjection(), width, height, x, y, PICK_TOLERANCE_PX);
  }

  cameraView(): CameraView {
    const frustum = new THREE.Frustum().setFromProjectionMatrix(
      new THREE.Matrix4().multiplyMatrices(this.camera.projectionMatrix, this.camera.matrixWorldInverse),
    );
    const box = new THREE.Box3();
    const p = this.camera.position;
    return {
      position: [p.x, p.y, p.z],
      pixelsPerRadian: this.size.height / THREE.MathUtils.degToRad(this.camera.fov),
      visible: (min, max) => frustum.intersectsBox(box.set(new THREE.Vector3(...min), new THREE.Vector3(...max))),
    };
  }

  // ---- overlays ----
  addLabel(anchor: Vec3, html: string, className: string): HTMLElement {
    const element = document.createElement("div");
    element.className = `label ${className}`;
    element.innerHTML = html;
    this.labelLayer.appendChild(element);
    this.labels.push({ anchor, element });
    this.requestRender();
    return element;
  }

  // Labels follow their anchors; close ones (two pipes a few cm apart) are
  // moved apart by layoutLabels, result labels first, with a leader line
  // from the anchor to a moved label.
  private placeLabels(): void {
    const { width, height } = this.size;
    const vp = this.viewProjection();
    const shown: { label: Label; anchor: { x: number; y: number }; box: LabelBox; dx: number; dy: number }[] = [];
    for (const l of this.labels) {
      const s = projectToScreen(vp, width, height, l.anchor);
      const visible = s !== null && s.x >= 0 && s.y >= 0 && s.x <= width && s.y <= height;
      l.element.style.display = visible ? "" : "none";
      if (!visible || !s) continue;
      // The CSS margin puts the label up and right of its anchor.
      const style = getComputedStyle(l.element);
      const dx = parseFloat(style.marginLeft) || 0, dy = parseFloat(style.marginTop) || 0;
      shown.push({ label: l, anchor: s, box: { x: s.x + dx, y: s.y + dy, width: l.element.offsetWidth, height: l.element.offsetHeight }, dx, dy });
    }
    const priority = (l: Label) => (l.element.classList.contains("result-label") ? 0 : 1);
    shown.sort((a, b) => priority(a.label) - priority(b.label));
    const placed = layoutLabels(shown.map((v) => v.box), { width, height });
    while (this.leaders.firstChild) this.leaders.firstChild.remove();
    shown.forEach((v, i) => {
      const p = placed[i];
      v.label.element.style.transform = `translate(${Math.round(p.x - v.dx)}px, ${Math.round(p.y - v.dy)}px)`;
      if (!p.moved) return;
      const line = document.createElementNS(SVG_NS, "line");
      const toY = p.y + v.box.height / 2;
      line.setAttribute("x1", String(v.anchor.x));
      line.setAttribute("y1", String(v.anchor.y));
      line.setAttribute("x2", String(Math.max(p.x, Math.min(v.anchor.x, p.x + v.box.width))));
      line.setAttribute("y2", String(toY < v.anchor.y ? p.y + v.box.height : p.y));
      this.leaders.appendChild(line);
    });
  }

  clearLabels(className: string): void {
    for (let i = this.labels.length - 1; i >= 0; i--) {
      if (this.labels[i].element.classList.contains(className)) {
        this.labels[i].element.remove();
        this.labels.splice(i, 1);
      }
    }
  }

  setMarkers(markers: { local: Vec3; color: number; label?: string }[]): void {
    disposeChildren(this.markers);
    this.clearLabels("pick-label");
    const size = this.markerSize();
    for (const m of markers) {
      const mesh = new THREE.Mesh(
        new THREE.SphereGeometry(size, 16, 12),
        new THREE.MeshBasicMaterial({ color: m.color, depthTest: false, transparent: true, opacity: 0.95 }),
      );
      mesh.renderOrder = 10;
      mesh.position.set(...m.local);
      this.markers.add(mesh);
      if (m.label) this.addLabel(m.local, m.label, "pick-label");
    }
    this.requestRender();
  }

  private markerSize(): number {
    const d = this.camera.position.distanceTo(this.controls.target);
    return Math.max(0.004, d * 0.004);
  }

  // Cylinders drawn over the points (meshes; their edge lines are not counted).
  get cylinderCount(): number {
    return this.results.children.filter((c) => (c as THREE.Mesh).isMesh).length;
  }

  clearResults(): void {
    disposeChildren(this.results);
    this.solids.clear();
    this.highlighted = null;
    this.clearLabels("result-label");
    this.requestRender();
  }

  // A component over the points, clickable by `id`: translucent and lit, or
  // a wireframe (a missing component at its design place).
  addSolid(id: string, solid: Solid, color: number, wireframe: boolean): void {
    const objects = this.drawSolid(solid, color, { opacity: wireframe ? 0.9 : 0.7, edgeOpacity: 0.35, wireframe });
    if (objects.length === 0) return;
    objects[0].userData.solidId = id;
    this.results.add(...objects);
    this.solids.set(id, objects);
    this.requestRender();
  }

  // The selected component stands out (opaque, white edges); the others fade.
  highlightSolid(id: string | null): void {
    this.highlighted = id;
    for (const [key, objects] of this.solids) {
      for (const o of objects) {
        const m = (o as THREE.Mesh).material as THREE.MeshBasicMaterial;
        const isMesh = (o as THREE.Mesh).isMesh;
        const base = isMesh ? (m.wireframe ? 0.9 : 0.7) : 0.35;
        m.opacity = id === null ? base : key === id ? (isMesh ? 0.95 : 1) : base * 0.6;
      }
    }
    this.requestRender();
  }

  get highlightedSolid(): string | null {
    return this.highlighted;
  }

  get solidCount(): number {
    return this.solids.size;
  }

  // A measured edge over the points; dashed when its length is a lower bound.
  addEdge(start: Vec3, end: Vec3, color: number, dashed: boolean): void {
    const geometry = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(...start), new THREE.Vector3(...end)]);
    const material = dashed
      ? new THREE.LineDashedMaterial({ color, dashSize: 0.05, gapSize: 0.04, depthTest: false })
      : new THREE.LineBasicMaterial({ color, depthTest: false });
    const line = new THREE.Line(geometry, material);
    if (dashed) line.computeLineDistances();
    line.renderOrder = 7;
    this.results.add(line);
    this.requestRender();
  }

  // A fitted pipe over the points (fit_pipes' result).
  addCylinder(start: Vec3, end: Vec3, radius: number, color: number): void {
    this.results.add(...this.drawSolid({ kind: "cylinder", start, end, radius }, color, { opacity: 0.62, edgeOpacity: 0.85, wireframe: false }));
    this.requestRender();
  }

  // The meshes of one solid: translucent and lit with white edges, or a
  // wireframe. Drawn over the points (no depth test): a result is never
  // hidden by the scan it came from.
  private drawSolid(solid: Solid, color: number, look: { opacity: number; edgeOpacity: number; wireframe: boolean }): THREE.Object3D[] {
    const geometry = solidGeometry(solid);
    if (!geometry) return [];
    const material = look.wireframe
      ? new THREE.MeshBasicMaterial({ color, wireframe: true, transparent: true, opacity: look.opacity, depthTest: false })
      : new THREE.MeshLambertMaterial({ color, transparent: true, opacity: look.opacity, side: THREE.DoubleSide, depthWrite: false, depthTest: false });
    const mesh = new THREE.Mesh(geometry, material);
    placeSolid(mesh, solid);
    mesh.renderOrder = look.wireframe ? 6 : 5;
    if (look.wireframe) return [mesh];
    const edges = new THREE.LineSegments(
      new THREE.EdgesGeometry(geometry, 30),
      new THREE.LineBasicMaterial({ color: 0xffffff, transparent: true, opacity: look.edgeOpacity, depthTest: false }),
    );
    edges.position.copy(mesh.position);
    edges.quaternion.copy(mesh.quaternion);
    edges.renderOrder = 6;
    return [mesh, edges];
  }
}

const SEGMENTS = 40;

function solidGeometry(solid: Solid): THREE.BufferGeometry | null {
  if (solid.kind === "sphere") return solid.radius > 0 ? new THREE.SphereGeometry(solid.radius, 20, 14) : null;
  const length = new THREE.Vector3(...solid.start).distanceTo(new THREE.Vector3(...solid.end));
  if (!(length > 0)) return null;
  if (solid.kind === "cylinder") return solid.radius > 0 ? new THREE.CylinderGeometry(solid.radius, solid.radius, length, SEGMENTS, 1, true) : null;
  // Box: x = width, y = the axis, z = height (placeSolid turns y onto the axis).
  return solid.width > 0 && solid.height > 0 ? new THREE.BoxGeometry(solid.width, length, solid.height) : null;
}

// Moves a geometry built around the origin along +y onto the solid's axis.
// A box keeps its width horizontal (its height vertical); a vertical duct
// has its width along x.
function placeSolid(mesh: THREE.Object3D, solid: Solid): void {
  if (solid.kind === "sphere") {
    mesh.position.set(...solid.centre);
    return;
  }
  const a = new THREE.Vector3(...solid.start);
  const b = new THREE.Vector3(...solid.end);
  const axis = b.clone().sub(a).normalize();
  mesh.position.copy(a).add(b).multiplyScalar(0.5);
  if (solid.kind === "cylinder") {
    mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), axis);
    return;
  }
  const up = new THREE.Vector3(0, 0, 1);
  const across = Math.abs(axis.z) < 0.9 ? up.clone().cross(axis).normalize() : new THREE.Vector3(1, 0, 0).sub(axis.clone().multiplyScalar(axis.x)).normalize();
  const vertical = across.clone().cross(axis);  // right-handed: (across, axis, vertical)
  mesh.quaternion.setFromRotationMatrix(new THREE.Matrix4().makeBasis(across, axis, vertical));
}

function disposeChildren(group: THREE.Group): void {
  for (const child of [...group.children]) {
    group.remove(child);
    const mesh = child as THREE.Mesh;
    mesh.geometry?.dispose();
    (mesh.material as THREE.Material | undefined)?.dispose?.();
  }
}
