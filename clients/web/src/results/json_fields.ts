// Checked reads of report.json members: a member the dashboard draws must
// have the right type, else an error names it (never a silently wrong shape).
import type { Vec3 } from "../api/client";

export function vec3(v: unknown, what: string): Vec3 {
  if (!Array.isArray(v) || v.length !== 3 || !v.every((x) => typeof x === "number" && Number.isFinite(x))) {
    throw new Error(`report.json: ${what} is not [x, y, z]`);
  }
  return [v[0], v[1], v[2]];
}

// A finite number; null/absent gives `fallback` (an error when there is none).
export function finite(v: unknown, what: string, fallback?: number | null): number | null {
  if ((v === undefined || v === null) && fallback !== undefined) return fallback;
  if (typeof v !== "number" || !Number.isFinite(v)) throw new Error(`report.json: ${what} is not a number`);
  return v;
}
