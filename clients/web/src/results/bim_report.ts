// bim_update's report.json (core/bim_update/bim_update_report.cpp): per
// design component (then the extra scanned ones) its status, design and
// as-built geometry in the design's frame (global, m), and the deviation;
// the registration's scan-to-design transform; the summary and the
// per-class point counts. Only what the dashboard draws or lists is read;
// unknown members are ignored, a drawn member of the wrong type is an error
// naming it (never a silently misplaced component).
import type { Vec3 } from "../api/client";
import { finite, vec3 } from "./json_fields";

export type BimStatus = "confirmed" | "corrected" | "missing" | "extra";
export type BimType = "pipe_segment" | "pipe_fitting" | "duct_segment" | "duct_fitting";

export type BimSection =
  | { shape: "round"; radius: number }
  | { shape: "rectangular"; width: number; height: number }  // width horizontal, height vertical
  | { shape: "unknown" };

export type BimGeometry =
  | { kind: "segment"; start: Vec3; end: Vec3; length: number; section: BimSection }
  | { kind: "fitting"; centre: Vec3; section: BimSection };

export interface BimComponent {
  guid: string;
  name: string;
  type: BimType;
  fitting: string | null;  // "elbow", "tee", "reducer", "other" for fittings
  status: BimStatus;
  design: BimGeometry | null;    // null for an extra component
  asBuilt: BimGeometry | null;   // null for a missing one
  deviation: number | null;      // m
  confidence: number | null;
  corrections: number;
  inferred: boolean;
  sizeDiffers: boolean;
}

export interface BimSummary {
  confirmed: number;
  corrected: number;
  missing: number;
  extra: number;
  meanDeviation: number | null;  // m
  maxDeviation: number | null;
}

export interface BimReport {
  designFile: string;
  scanToDesign: number[];  // 4x4, row-major
  summary: BimSummary;
  components: BimComponent[];
  classes: { name: string; points: number; fraction: number }[];
}

const STATUSES: readonly string[] = ["confirmed", "corrected", "missing", "extra"];
const TYPES: readonly string[] = ["pipe_segment", "pipe_fitting", "duct_segment", "duct_fitting"];

export const isSegmentType = (t: BimType): boolean => t === "pipe_segment" || t === "duct_segment";

function section(v: unknown, what: string): BimSection {
  const s = v as Record<string, unknown> | null;
  if (!s || typeof s !== "object") throw new Error(`report.json: ${what} is not a section`);
  if (s.shape === "round") {
    const radius = finite(s.radius ?? (typeof s.diameter === "number" ? s.diameter / 2 : undefined), `${what}.radius`)!;
    return { shape: "round", radius };
  }
  if (s.shape === "rectangular") {
    return { shape: "rectangular", width: finite(s.width, `${what}.width`)!, height: finite(s.height, `${what}.height`)! };
  }
  return { shape: "unknown" };
}

function geometry(v: unknown, segment: boolean, what: string): BimGeometry | null {
  if (v === null || v === undefined) return null;
  const g = v as Record<string, unknown>;
  if (typeof g !== "object") throw new Error(`report.json: ${what} is not an object`);
  const s = section(g.section, `${what}.section`);
  if (segment) {
    const start = vec3(g.start, `${what}.start`);
    const end = vec3(g.end, `${what}.end`);
    const length = finite(g.length, `${what}.length`, Math.hypot(end[0] - start[0], end[1] - start[1], end[2] - start[2]))!;
    return { kind: "segment", start, end, length, section: s };
  }
  return { kind: "fitting", centre: vec3(g.centre, `${what}.centre`), section: s };
}

function matrix(v: unknown): number[] {
  if (v === undefined || v === null) return [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  const rows = v as unknown[];
  if (!Array.isArray(rows) || rows.length !== 4) throw new Error("report.json: registration.scan_to_design is not 4x4");
  const out: number[] = [];
  rows.forEach((r, i) => {
    if (!Array.isArray(r) || r.length !== 4) throw new Error("report.json: registration.scan_to_design is not 4x4");
    r.forEach((x, j) => out.push(finite(x, `registration.scan_to_design[${i}][${j}]`)!));
  });
  return out;
}

function component(c: Record<string, unknown>, i: number): BimComponent {
  const where = `components[${i}]`;
  if (typeof c !== "object" || c === null) throw new Error(`report.json: ${where} is not an object`);
  if (typeof c.guid !== "string") throw new Error(`report.json: ${where}.guid is not a string`);
  if (typeof c.status !== "string" || !STATUSES.includes(c.status)) throw new Error(`report.json: ${where}.status is not one of ${STATUSES.join(", ")}`);
  if (typeof c.type !== "string" || !TYPES.includes(c.type)) throw new Error(`report.json: ${where}.type is not one of ${TYPES.join(", ")}`);
  const type = c.type as BimType;
  const status = c.status as BimStatus;
  const segment = isSegmentType(type);
  const design = geometry(c.design, segment, `${where}.design`);
  const asBuilt = geometry(c.as_built, segment, `${where}.as_built`);
  if (!design && !asBuilt) throw new Error(`report.json: ${where} has neither design nor as_built geometry`);
  if (status === "missing" && !design) throw new Error(`report.json: ${where} is missing but has no design geometry`);
  return {
    guid: c.guid,
    name: typeof c.name === "string" ? c.name : "",
    type,
    fitting: typeof c.fitting === "string" ? c.fitting : null,
    status,
    design,
    asBuilt,
    // An extra component has no design to deviate from (the writer puts 0).
    deviation: status === "extra" ? null : finite(c.deviation, `${where}.deviation`, null),
    confidence: finite(c.match_confidence, `${where}.match_confidence`, null),
    corrections: Number(c.corrections ?? 0) || 0,
    inferred: c.inferred === true,
    sizeDiffers: c.size_differs === true,
  };
}

export function parseBimReport(text: string): BimReport {
  const json = JSON.parse(text) as Record<string, unknown>;
  if (!json || !Array.isArray(json.components)) throw new Error("report.json: not a bim_update report (no components)");
  if (json.units !== undefined && json.units !== "m") throw new Error(`report.json: units ${String(json.units)}, expected m`);
  const reg = (json.registration ?? {}) as Record<string, unknown>;
  const sum = (json.summary ?? {}) as Record<string, unknown>;
  const classes = (json.classes ?? {}) as Record<string, Record<string, unknown>>;
  const design = (json.design ?? {}) as Record<string, unknown>;
  return {
    designFile: typeof design.file === "string" ? design.file : "",
    scanToDesign: matrix(reg.scan_to_design),
    summary: {
      confirmed: Number(sum.confirmed ?? 0),
      corrected: Number(sum.corrected ?? 0),
      missing: Number(sum.missing ?? 0),
      extra: Number(sum.extra ?? 0),
      meanDeviation: finite(sum.mean_deviation, "summary.mean_deviation", null),
      maxDeviation: finite(sum.max_deviation, "summary.max_deviation", null),
    },
    components: json.components.map((c, i) => component(c as Record<string, unknown>, i)),
    classes: Object.entries(classes).map(([name, v]) => ({ name, points: Number(v?.points ?? 0), fraction: Number(v?.fraction ?? 0) })),
  };
}

// What is drawn: the as-built geometry where there is one (confirmed,
// corrected, extra), else the design's (missing).
export function drawnGeometry(c: BimComponent): BimGeometry {
  return (c.asBuilt ?? c.design)!;
}

// ---- colours ----

export interface DeviationBand {
  label: string;
  color: number;
  upTo: number;  // m; the band holds deviations up to this (Infinity for the last)
}

// Green within 10 mm (the paper's end-point accuracy), red from 150 mm (the
// largest shift the design priors correct).
export const DEVIATION_BANDS: readonly DeviationBand[] = [
  { label: "≤ 10 mm", color: 0x40c057, upTo: 0.01 },
  { label: "10–50 mm", color: 0xfab005, upTo: 0.05 },
  { label: "50–150 mm", color: 0xfd7e14, upTo: 0.15 },
  { label: "≥ 150 mm", color: 0xfa5252, upTo: Infinity },
];
export const MISSING_COLOR = 0x868e96;
export const EXTRA_COLOR = 0xe64980;
export const UNMEASURED_COLOR = 0x74c0fc;  // placed, but no deviation given

// Green up to and including 10 mm; each later band from its lower bound on.
export function deviationColor(deviation: number): number {
  const [green, yellow, orange, red] = DEVIATION_BANDS;
  if (deviation <= green.upTo) return green.color;
  if (deviation < yellow.upTo) return yellow.color;
  if (deviation < orange.upTo) return orange.color;
  return red.color;
}

export function componentColor(c: BimComponent): number {
  if (c.status === "missing") return MISSING_COLOR;
  if (c.status === "extra") return EXTRA_COLOR;
  return c.deviation === null ? UNMEASURED_COLOR : deviationColor(c.deviation);
}

// ---- the results table ----

export type BimSortKey = "deviation" | "status" | "type" | "guid";

const STATUS_ORDER: Record<BimStatus, number> = { corrected: 0, confirmed: 1, missing: 2, extra: 3 };

// A sorted copy. Components without a deviation (missing, unmeasured) come
// last whichever the direction, so "largest first" starts with the worst
// measured one.
export function sortComponents(list: readonly BimComponent[], key: BimSortKey, descending: boolean): BimComponent[] {
  const sign = descending ? -1 : 1;
  const byKey = (a: BimComponent, b: BimComponent): number => {
    switch (key) {
      case "deviation":
        return a.deviation === null || b.deviation === null ? 0 : sign * (a.deviation - b.deviation);
      case "status":
        return sign * (STATUS_ORDER[a.status] - STATUS_ORDER[b.status]);
      case "type":
        return sign * a.type.localeCompare(b.type);
      default:
        return sign * a.guid.localeCompare(b.guid);
    }
  };
  return [...list].sort((a, b) => {
    if (key === "deviation" && (a.deviation === null) !== (b.deviation === null)) return a.deviation === null ? 1 : -1;
    return byKey(a, b) || a.guid.localeCompare(b.guid);
  });
}

// ---- text ----

export function deviationText(d: number | null): string {
  return d === null ? "—" : `${deviationMm(d)} mm`;
}

// The number alone, for a column headed in mm.
export function deviationMm(d: number | null): string {
  return d === null ? "—" : (d * 1000).toFixed(d < 0.1 ? 1 : 0);
}

export function typeLabel(c: BimComponent): string {
  const what = c.type.startsWith("pipe") ? "pipe" : "duct";
  return isSegmentType(c.type) ? what : `${what} ${c.fitting ?? "fitting"}`;
}

export function sectionText(s: BimSection): string {
  if (s.shape === "round") return `Ø ${(s.radius * 2000).toFixed(0)} mm`;
  if (s.shape === "rectangular") return `${(s.width * 1000).toFixed(0)} × ${(s.height * 1000).toFixed(0)} mm`;
  return "size unknown";
}

const xyz = (p: Vec3): string => p.map((v) => v.toFixed(3)).join(", ");

export function geometryLines(g: BimGeometry | null): string[] {
  if (!g) return ["—"];
  if (g.kind === "fitting") return [`centre ${xyz(g.centre)}`, sectionText(g.section)];
  return [`start ${xyz(g.start)}`, `end ${xyz(g.end)}`, `${g.length.toFixed(3)} m · ${sectionText(g.section)}`];
}

// ---- frames ----

// The inverse of a rigid 4x4 (rotation + translation), row-major: takes
// design-frame points back into the scan's frame for drawing over the scan.
export function invertRigid(m: readonly number[]): number[] {
  const r = [m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]];
  const t = [m[3], m[7], m[11]];
  const out = [r[0], r[3], r[6], 0, r[1], r[4], r[7], 0, r[2], r[5], r[8], 0, 0, 0, 0, 1];
  for (let i = 0; i < 3; i++) out[4 * i + 3] = -(out[4 * i] * t[0] + out[4 * i + 1] * t[1] + out[4 * i + 2] * t[2]);
  return out;
}

export function applyTransform(m: readonly number[], p: Vec3): Vec3 {
  return [
    m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + m[3],
    m[4] * p[0] + m[5] * p[1] + m[6] * p[2] + m[7],
    m[8] * p[0] + m[9] * p[1] + m[10] * p[2] + m[11],
  ];
}

export function isIdentity(m: readonly number[]): boolean {
  return m.every((v, i) => v === (i % 5 === 0 ? 1 : 0));
}
