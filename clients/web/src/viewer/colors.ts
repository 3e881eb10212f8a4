// Point colours per mode. Class labels mean different things by source: a
// generated scan follows core/synth's table (docs/synth.md: 1 ground ... 9
// clutter); bim_update's classes.ply follows core/bim/scan_class.h (0 other
// ... 6 structure). Each scheme has its own palette and legend.
export type ColorMode = "height" | "intensity" | "rgb" | "segment" | "class";
export type ClassScheme = "synth" | "mep";

type Rgb = [number, number, number];

interface ClassEntry {
  name: string;
  color: Rgb;
}

const CLASS_TABLES: Record<ClassScheme, Record<number, ClassEntry>> = {
  synth: {
    1: { name: "ground", color: [0.55, 0.47, 0.36] }, 2: { name: "wall", color: [0.62, 0.64, 0.68] },
    3: { name: "steel", color: [0.29, 0.53, 0.85] }, 4: { name: "pipe", color: [0.95, 0.62, 0.2] },
    5: { name: "precast", color: [0.72, 0.72, 0.62] }, 6: { name: "rebar", color: [0.82, 0.33, 0.29] },
    7: { name: "outlier", color: [0.85, 0.2, 0.75] }, 8: { name: "mixed pixel", color: [0.5, 0.3, 0.8] },
    9: { name: "clutter", color: [0.45, 0.7, 0.45] },
  },
  // MEP classes stand out in saturated hues; structure, the bulk of a
  // ceiling scan, recedes in slate; "other" (hangers, clutter) is khaki.
  mep: {
    0: { name: "other", color: [0.66, 0.6, 0.4] }, 1: { name: "pipe", color: [0.98, 0.6, 0.12] },
    2: { name: "duct", color: [0.3, 0.67, 0.97] }, 3: { name: "elbow", color: [0.93, 0.27, 0.52] },
    4: { name: "tee", color: [0.62, 0.48, 1.0] }, 5: { name: "reducer", color: [0.1, 0.8, 0.6] },
    6: { name: "structure", color: [0.42, 0.46, 0.52] },
  },
};

const UNKNOWN_CLASS: Rgb = [0.3, 0.3, 0.3];

// The scheme of a dataset's labels: bim_update registers its classified scan
// as a dataset from the artifact classes.ply.
export function classSchemeOf(dataset: { provenance?: { artifactName: string } }): ClassScheme {
  return /(^|\/)classes\.ply$/.test(dataset.provenance?.artifactName ?? "") ? "mep" : "synth";
}

// The legend: label, name and CSS colour, in label order.
export function classLegend(scheme: ClassScheme): { label: number; name: string; css: string }[] {
  return Object.entries(CLASS_TABLES[scheme]).map(([label, e]) => ({ label: Number(label), name: e.name, css: cssColor(e.color) }));
}

export function cssColor(c: Rgb): string {
  return `rgb(${c.map((v) => Math.round(v * 255)).join(", ")})`;
}

export function hexCss(color: number): string {
  return `#${color.toString(16).padStart(6, "0")}`;
}

// A perceptually ordered ramp (blue - cyan - green - yellow - red), t in [0, 1].
const RAMP: [number, number, number][] = [
  [0.19, 0.07, 0.23], [0.27, 0.38, 0.85], [0.16, 0.73, 0.86], [0.33, 0.9, 0.45], [0.84, 0.87, 0.22],
  [0.98, 0.55, 0.15], [0.8, 0.18, 0.08],
];

export function ramp(t: number, out: Float32Array, at: number): void {
  const x = Math.min(1, Math.max(0, t)) * (RAMP.length - 1);
  const i = Math.min(RAMP.length - 2, Math.floor(x));
  const f = x - i;
  for (let c = 0; c < 3; c++) out[at + c] = RAMP[i][c] * (1 - f) + RAMP[i + 1][c] * f;
}

export function classColor(label: number, out: Float32Array, at: number, scheme: ClassScheme = "synth"): void {
  const c = CLASS_TABLES[scheme][label]?.color ?? UNKNOWN_CLASS;
  out[at] = c[0];
  out[at + 1] = c[1];
  out[at + 2] = c[2];
}

// A stable, well-spread colour per segment id; -1 (none) is dim grey.
export function segmentColor(id: number, out: Float32Array, at: number): void {
  if (id < 0) {
    out[at] = out[at + 1] = out[at + 2] = 0.3;
    return;
  }
  const hue = ((id * 0.618033988749895) % 1) * 6;
  const s = 0.65, v = 0.92;
  const i = Math.floor(hue), f = hue - i;
  const p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  const rgb = [[v, t, p], [q, v, p], [p, v, t], [p, q, v], [t, p, v], [v, p, q]][i % 6];
  out[at] = rgb[0];
  out[at + 1] = rgb[1];
  out[at + 2] = rgb[2];
}
