// What the viewer draws for a bim_update component: a cylinder for a round
// segment, a box for a rectangular one, a sphere at a fitting's centre; the
// as-built geometry where there is one, else the design's as a wireframe
// (missing); coloured by deviation (bim_report.ts). Points go from the
// design's frame to the open cloud's local frame through `toLocal`.
import type { Vec3 } from "../api/client";
import type { Solid } from "../viewer/viewer";
import { componentColor, drawnGeometry, type BimComponent, type BimSection } from "./bim_report";

export interface DrawnSolid {
  solid: Solid;
  color: number;
  wireframe: boolean;
}

// A fitting's sphere reads over the segments it joins.
const FITTING_SCALE = 1.25;
// A component of unknown section is drawn at this radius (m), so it is still seen.
const UNKNOWN_RADIUS = 0.03;

function halfSize(s: BimSection): number {
  if (s.shape === "round") return s.radius;
  if (s.shape === "rectangular") return Math.max(s.width, s.height) / 2;
  return UNKNOWN_RADIUS;
}

export function componentSolid(c: BimComponent, toLocal: (design: Vec3) => Vec3): DrawnSolid {
  const g = drawnGeometry(c);
  const color = componentColor(c);
  const wireframe = c.status === "missing";
  if (g.kind === "fitting") return { solid: { kind: "sphere", centre: toLocal(g.centre), radius: halfSize(g.section) * FITTING_SCALE }, color, wireframe };
  const start = toLocal(g.start), end = toLocal(g.end);
  const s = g.section;
  const solid: Solid = s.shape === "rectangular"
    ? { kind: "box", start, end, width: s.width, height: s.height }
    : { kind: "cylinder", start, end, radius: halfSize(s) };
  return { solid, color, wireframe };
}

// Where a component's label and the camera's framing go: its middle, local.
export function componentCentre(c: BimComponent, toLocal: (design: Vec3) => Vec3): Vec3 {
  const g = drawnGeometry(c);
  if (g.kind === "fitting") return toLocal(g.centre);
  const a = toLocal(g.start), b = toLocal(g.end);
  return [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2];
}
