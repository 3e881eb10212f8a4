import { describe, expect, it } from "vitest";
import { classColor, classLegend, classSchemeOf } from "./colors";

function rgb(label: number, scheme: "synth" | "mep"): number[] {
  const out = new Float32Array(3);
  classColor(label, out, 0, scheme);
  return Array.from(out);
}

describe("class palettes", () => {
  it("names bim_update's classes 0..6 in the legend, each in its own colour", () => {
    const legend = classLegend("mep");
    expect(legend.map((e) => [e.label, e.name])).toEqual([[0, "other"], [1, "pipe"], [2, "duct"], [3, "elbow"], [4, "tee"], [5, "reducer"], [6, "structure"]]);
    expect(new Set(legend.map((e) => e.css)).size).toBe(7);
    // Readable: neighbouring MEP classes differ clearly (sum of channel differences > 0.4).
    for (let a = 0; a <= 6; a++) {
      for (let b = a + 1; b <= 6; b++) {
        const d = rgb(a, "mep").reduce((s, v, i) => s + Math.abs(v - rgb(b, "mep")[i]), 0);
        expect(d, `${legend[a].name} vs ${legend[b].name}`).toBeGreaterThan(0.4);
      }
    }
  });

  it("keeps the generated scans' table for other clouds, and unknown labels dark grey", () => {
    expect(classLegend("synth").map((e) => e.name)).toContain("mixed pixel");
    expect(rgb(4, "synth")).not.toEqual(rgb(4, "mep"));  // 4 is pipe in one table, tee in the other
    expect(rgb(42, "mep")).toEqual([0.3, 0.3, 0.3].map((v) => Math.fround(v)));
    expect(rgb(0, "synth")).toEqual([0.3, 0.3, 0.3].map((v) => Math.fround(v)));
  });

  it("reads the scheme from the dataset's provenance", () => {
    expect(classSchemeOf({ provenance: { artifactName: "classes.ply" } })).toBe("mep");
    expect(classSchemeOf({ provenance: { artifactName: "cleaned.ply" } })).toBe("synth");
    expect(classSchemeOf({})).toBe("synth");
  });
});
