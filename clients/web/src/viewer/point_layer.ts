// The loaded points of one view as three.js Points (one object per tile
// part), coloured by the chosen mode.
import * as THREE from "three";
import type { Vec3 } from "../api/client";
import { classColor, ramp, segmentColor, type ClassScheme, type ColorMode } from "./colors";
import type { TilePart } from "./lod_loader";
import type { PickablePoints } from "./picking";

interface LoadedPart {
  part: TilePart;
  geometry: THREE.BufferGeometry;
  colors: Float32Array;
}

// A round sprite so points read as dots, not squares.
function discTexture(): THREE.Texture {
  const size = 64;
  const canvas = document.createElement("canvas");
  canvas.width = canvas.height = size;
  const g = canvas.getContext("2d")!;
  g.beginPath();
  g.arc(size / 2, size / 2, size / 2 - 1, 0, Math.PI * 2);
  g.fillStyle = "#fff";
  g.fill();
  const texture = new THREE.CanvasTexture(canvas);
  texture.colorSpace = THREE.SRGBColorSpace;
  return texture;
}

export class PointLayer {
  readonly group = new THREE.Group();
  private readonly parts: LoadedPart[] = [];
  private readonly material: THREE.PointsMaterial;
  private mode_: ColorMode = "height";
  private scheme_: ClassScheme = "synth";

  constructor(
    private readonly heightRange: [number, number], // local z
    readonly channels: readonly string[],
  ) {
    this.material = new THREE.PointsMaterial({
      size: 2.5,
      sizeAttenuation: false,
      vertexColors: true,
      map: typeof document !== "undefined" ? discTexture() : null,
      alphaTest: 0.5,
      transparent: false,
    });
  }

  get mode(): ColorMode {
    return this.mode_;
  }
  get pointCount(): number {
    return this.parts.reduce((n, p) => n + p.part.count, 0);
  }
  set pointSize(px: number) {
    this.material.size = px;
  }
  get pointSize(): number {
    return this.material.size;
  }

  // Modes this view's channels allow.
  availableModes(): ColorMode[] {
    const modes: ColorMode[] = ["height"];
    if (this.channels.includes("intensity")) modes.push("intensity");
    if (this.channels.includes("rgb")) modes.push("rgb");
    if (this.channels.includes("object_id")) modes.push("segment");
    if (this.channels.includes("label")) modes.push("class");
    return modes;
  }

  addTilePart(part: TilePart): void {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.BufferAttribute(part.positions, 3));
    const colors = new Float32Array(part.count * 3);
    this.colorize(part, colors);
    geometry.setAttribute("color", new THREE.BufferAttribute(colors, 3));
    geometry.computeBoundingSphere();
    const points = new THREE.Points(geometry, this.material);
    points.frustumCulled = true;
    this.group.add(points);
    this.parts.push({ part, geometry, colors });
  }

  get classScheme(): ClassScheme {
    return this.scheme_;
  }

  // What the labels mean (the palette of the class mode).
  setClassScheme(scheme: ClassScheme): void {
    this.scheme_ = scheme;
    if (this.mode_ === "class") this.setMode("class");
  }

  setMode(mode: ColorMode): void {
    this.mode_ = this.availableModes().includes(mode) ? mode : "height";
    for (const p of this.parts) {
      this.colorize(p.part, p.colors);
      (p.geometry.getAttribute("color") as THREE.BufferAttribute).needsUpdate = true;
    }
  }

  private colorize(part: TilePart, out: Float32Array): void {
    const [z0, z1] = this.heightRange;
    const span = Math.max(z1 - z0, 1e-6);
    for (let i = 0; i < part.count; i++) {
      const at = 3 * i;
      switch (this.mode_) {
        case "intensity": {
          const v = 0.12 + 0.88 * Math.sqrt(part.intensity![i] / 65535);
          out[at] = out[at + 1] = out[at + 2] = v;
          break;
        }
        case "rgb":
          out[at] = part.rgb![at] / 255;
          out[at + 1] = part.rgb![at + 1] / 255;
          out[at + 2] = part.rgb![at + 2] / 255;
          break;
        case "segment":
          segmentColor(part.objectIds![i], out, at);
          break;
        case "class":
          classColor(part.labels![i], out, at, this.scheme_);
          break;
        default:
          ramp((part.positions[at + 2] - z0) / span, out, at);
      }
    }
  }

  pickables(): PickablePoints[] {
    return this.parts.map((p) => ({ positions: p.part.positions, count: p.part.count }));
  }

  pointAt(layer: number, index: number): Vec3 {
    const p = this.parts[layer].part.positions;
    return [p[3 * index], p[3 * index + 1], p[3 * index + 2]];
  }

  // The segment (object id) of a point, or null when the view has none.
  objectIdAt(layer: number, index: number): number | null {
    return this.parts[layer].part.objectIds?.[index] ?? null;
  }

  // Points of one segment near `local` (within `radius`), nearest first.
  pointsOfObject(objectId: number, local: Vec3, radius: number, limit: number): Vec3[] {
    const found: { p: Vec3; d: number }[] = [];
    for (const { part } of this.parts) {
      if (!part.objectIds) return [];
      for (let i = 0; i < part.count; i++) {
        if (part.objectIds[i] !== objectId) continue;
        const p: Vec3 = [part.positions[3 * i], part.positions[3 * i + 1], part.positions[3 * i + 2]];
        const d = Math.hypot(p[0] - local[0], p[1] - local[1], p[2] - local[2]);
        if (d <= radius) found.push({ p, d });
      }
    }
    return found.sort((a, b) => a.d - b.d).slice(0, limit).map((f) => f.p);
  }

  dispose(): void {
    for (const p of this.parts) p.geometry.dispose();
    this.material.map?.dispose();
    this.material.dispose();
  }
}
