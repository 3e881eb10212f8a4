// measure's report.json (server/handlers/measure_report.h,
// docs/jobs-measure.md): the component's edges (global start/end, length,
// open when an end is not a corner) and its dimensions. Only what the
// dashboard draws is read; unknown members are ignored, a drawn member of
// the wrong type is an error naming it.
import type { Vec3 } from "../api/client";
import { finite, vec3 } from "./json_fields";

export interface MeasuredEdge {
  id: string;
  start: Vec3;
  end: Vec3;
  length: number;       // m
  open: boolean;        // an end is not at a corner: the length is a lower bound
  uncertainty: number;  // m, 0 when not given
}

export interface MeasuredDimension {
  name: string;
  kind: string;  // "edge_length", "face_distance", "angle"
  value: number;
  unit: string;  // "m" or "deg"
  uncertainty: number;
}

export interface MeasureResult {
  edges: MeasuredEdge[];
  dimensions: MeasuredDimension[];
  partial: boolean;
  checks: { name: string; pass: boolean }[];
}

const idText = (v: unknown): string => (Array.isArray(v) ? v.join("-") : String(v ?? ""));

export function parseMeasureReport(text: string): MeasureResult {
  const json = JSON.parse(text) as Record<string, unknown>;
  if (!json || !Array.isArray(json.edges)) throw new Error("report.json: no edges array (not a measure report)");
  const edges = json.edges.map((e: Record<string, unknown>, i: number) => ({
    id: idText(e.id),
    start: vec3(e.start, `edges[${i}].start`),
    end: vec3(e.end, `edges[${i}].end`),
    length: finite(e.length, `edges[${i}].length`)!,
    open: e.open === true,
    uncertainty: finite(e.uncertainty, `edges[${i}].uncertainty`, 0)!,
  }));
  const dims = Array.isArray(json.dimensions) ? json.dimensions : [];
  const dimensions = dims.map((d: Record<string, unknown>, i: number) => ({
    name: String(d.name ?? `dimension ${i + 1}`),
    kind: String(d.kind ?? ""),
    value: finite(d.value, `dimensions[${i}].value`)!,
    unit: String(d.unit ?? "m"),
    uncertainty: finite(d.uncertainty, `dimensions[${i}].uncertainty`, 0)!,
  }));
  const design = json.design as { checks?: Record<string, unknown>[] } | undefined;
  const checks = (design?.checks ?? []).map((c) => ({ name: String(c.name ?? ""), pass: c.pass === true }));
  return { edges, dimensions, partial: json.partial === true, checks };
}

// "1.234 m ± 2 mm", "90.1°": as the labels show a value.
export function dimensionText(value: number, unit: string, uncertainty = 0): string {
  if (unit === "deg") return `${value.toFixed(1)}°${uncertainty > 0 ? ` ± ${uncertainty.toFixed(1)}°` : ""}`;
  const mm = uncertainty * 1000;
  return `${value.toFixed(3)} m${uncertainty > 0 ? ` ± ${mm < 10 ? mm.toFixed(1) : mm.toFixed(0)} mm` : ""}`;
}
