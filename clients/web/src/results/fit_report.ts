// fit_pipes' report.json (docs/algorithms-fitting-pipes.md): one entry per
// seed object, global coordinates. Unknown members are ignored; a member of
// the wrong type is an error naming it, never a silently wrong cylinder.
import type { Vec3 } from "../api/client";
import { finite, vec3 } from "./json_fields";

export interface PipeSegment {
  start: Vec3;
  end: Vec3;
  length: number;
}

export interface PipeResult {
  id: string;
  verdict: string;        // "pipe", "refused: ...", "flagged: ..."
  picks: Vec3[];
  radius: number | null;  // m
  nominal: { size: string; od: number; standard: string } | null;
  length: number | null;
  rms: number | null;
  segments: PipeSegment[];
}

export function parseFitReport(text: string): PipeResult[] {
  const json = JSON.parse(text) as { pipes?: unknown };
  if (!json || !Array.isArray(json.pipes)) throw new Error("report.json: no pipes array");
  return json.pipes.map((p: Record<string, unknown>, i: number) => {
    const where = `pipes[${i}]`;
    if (typeof p.id !== "string" || typeof p.verdict !== "string") throw new Error(`report.json: ${where} lacks id or verdict`);
    const nominal = p.nominal as Record<string, unknown> | null;
    const segments = Array.isArray(p.segments) ? p.segments : [];
    return {
      id: p.id,
      verdict: p.verdict,
      picks: Array.isArray(p.picks) ? p.picks.map((q, k) => vec3(q, `${where}.picks[${k}]`)) : [],
      radius: finite(p.radius, `${where}.radius`, null),
      nominal:
        nominal && typeof nominal.size === "string"
          ? { size: nominal.size, od: Number(nominal.od), standard: String(nominal.standard ?? "") }
          : null,
      length: finite(p.length, `${where}.length`, null),
      rms: finite(p.rms, `${where}.rms`, null),
      segments: segments.map((s: Record<string, unknown>, k: number) => ({
        start: vec3(s.start, `${where}.segments[${k}].start`),
        end: vec3(s.end, `${where}.segments[${k}].end`),
        length: Number(s.length),
      })),
    };
  });
}

export const isRefused = (p: PipeResult): boolean => p.verdict.startsWith("refused");

// "NPS 4 · Ø 114.3 mm" or, unsnapped, the fitted diameter.
export function sizeLabel(p: PipeResult): string {
  if (p.nominal) return `${p.nominal.size} · OD ${(p.nominal.od * 1000).toFixed(1)} mm`;
  if (p.radius !== null) return `Ø ${(p.radius * 2000).toFixed(1)} mm (no catalog size)`;
  return "";
}
