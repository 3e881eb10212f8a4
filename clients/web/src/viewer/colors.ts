// Point colours per mode. Classes follow core/synth's label table
// (docs/synth.md): 1 ground ... 9 clutter.
export type ColorMode = "height" | "intensity" | "rgb" | "segment" | "class";

export const CLASS_NAMES: Record<number, string> = {
  1: "ground", 2: "wall", 3: "steel", 4: "pipe", 5: "precast", 6: "rebar", 7: "outlier", 8: "mixed pixel", 9: "clutter",
};

const CLASS_COLORS: Record<number, [number, number, number]> = {
  1: [0.55, 0.47, 0.36], 2: [0.62, 0.64, 0.68], 3: [0.29, 0.53, 0.85], 4: [0.95, 0.62, 0.2],
  5: [0.72, 0.72, 0.62], 6: [0.82, 0.33, 0.29], 7: [0.85, 0.2, 0.75], 8: [0.5, 0.3, 0.8], 9: [0.45, 0.7, 0.45],
};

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

export function classColor(label: number, out: Float32Array, at: number): void {
  const c = CLASS_COLORS[label] ?? [0.5, 0.5, 0.5];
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
