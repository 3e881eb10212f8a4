// Picking a point by click: every loaded point is projected to the screen
// and the one nearest the camera among those within a screen-space
// tolerance of the click wins (a ray through sparse points rarely hits one
// exactly; the front-most candidate is the surface the user sees).
import type { Vec3 } from "../api/client";

export interface PickablePoints {
  positions: Float32Array; // x, y, z local
  count: number;
}

export interface PickHit {
  layer: number;
  index: number;
  local: Vec3;
  screenDistance: number; // px from the click
  depth: number;          // normalised device depth, -1 (near) .. 1 (far)
}

// `viewProjection`: column-major 4x4 (three.js Matrix4.elements) from local
// coordinates to clip space. Screen coordinates are CSS pixels from the
// canvas's top-left corner.
export function pickPoint(
  layers: readonly PickablePoints[],
  viewProjection: ArrayLike<number>,
  width: number,
  height: number,
  clickX: number,
  clickY: number,
  tolerancePx: number,
): PickHit | null {
  const m = viewProjection;
  const tol2 = tolerancePx * tolerancePx;
  let best: PickHit | null = null;
  // Depth decides among candidates, but only beyond a small band, so two
  // points of the same surface go to the one nearer the click.
  const depthBand = 1e-4;
  for (let l = 0; l < layers.length; l++) {
    const { positions, count } = layers[l];
    for (let i = 0; i < count; i++) {
      const x = positions[3 * i], y = positions[3 * i + 1], z = positions[3 * i + 2];
      const w = m[3] * x + m[7] * y + m[11] * z + m[15];
      if (w <= 0) continue; // behind the camera
      const cx = (m[0] * x + m[4] * y + m[8] * z + m[12]) / w;
      const cy = (m[1] * x + m[5] * y + m[9] * z + m[13]) / w;
      const cz = (m[2] * x + m[6] * y + m[10] * z + m[14]) / w;
      if (cz < -1 || cz > 1) continue;
      const sx = (cx + 1) * 0.5 * width;
      const sy = (1 - cy) * 0.5 * height;
      const dx = sx - clickX, dy = sy - clickY;
      const d2 = dx * dx + dy * dy;
      if (d2 > tol2) continue;
      const nearer = !best || cz < best.depth - depthBand || (Math.abs(cz - best.depth) <= depthBand && d2 < best.screenDistance ** 2);
      if (nearer) best = { layer: l, index: i, local: [x, y, z], screenDistance: Math.sqrt(d2), depth: cz };
    }
  }
  return best;
}

// Screen position (CSS px) of a local point, or null behind the camera.
export function projectToScreen(
  viewProjection: ArrayLike<number>,
  width: number,
  height: number,
  p: Vec3,
): { x: number; y: number } | null {
  const m = viewProjection;
  const [x, y, z] = p;
  const w = m[3] * x + m[7] * y + m[11] * z + m[15];
  if (w <= 0) return null;
  const cx = (m[0] * x + m[4] * y + m[8] * z + m[12]) / w;
  const cy = (m[1] * x + m[5] * y + m[9] * z + m[13]) / w;
  return { x: (cx + 1) * 0.5 * width, y: (1 - cy) * 0.5 * height };
}
