import { describe, expect, it } from "vitest";
import { dimensionText, parseMeasureReport } from "./measure_report";

const report = {
  units: "m", input: "yard.ply", partial: false,
  planes: [{ id: 0, equation: [0, 0, 1, -101.2] }],
  edges: [
    { id: [0, 1], start: [500001.0, 4000002.0, 101.2], end: [500013.0, 4000002.0, 101.2], length: 12.0, open: false, uncertainty: 0.002, start_corner: [0, 1, 2], end_corner: null },
    { id: [1, 2], start: [500001.0, 4000002.0, 101.2], end: [500001.0, 4000002.0, 102.0], length: 0.8, open: true },
  ],
  corners: [{ id: [0, 1, 2], point: [500001.0, 4000002.0, 101.2] }],
  dimensions: [
    { name: "length", kind: "edge_length", value: 12.0, uncertainty: 0.002, unit: "m", planes: [0, 1], open: false, overall: true },
    { name: "web angle", kind: "angle", value: 90.2, uncertainty: 0.1, unit: "deg", planes: [1, 2] },
  ],
  design: { checks: [{ name: "length", pass: true }, { name: "height", pass: false }] },
};

describe("parseMeasureReport", () => {
  it("reads edges, dimensions and design checks", () => {
    const r = parseMeasureReport(JSON.stringify(report));
    expect(r.edges).toHaveLength(2);
    expect(r.edges[0]).toMatchObject({ id: "0-1", length: 12.0, open: false, uncertainty: 0.002 });
    expect(r.edges[1].open).toBe(true);
    expect(r.edges[1].uncertainty).toBe(0);
    expect(r.dimensions.map((d) => dimensionText(d.value, d.unit, d.uncertainty))).toEqual(["12.000 m ± 2.0 mm", "90.2° ± 0.1°"]);
    expect(dimensionText(1.2, "m", 0.0003)).toBe("1.200 m ± 0.3 mm");
    expect(dimensionText(1.2, "m", 0.012)).toBe("1.200 m ± 12 mm");
    expect(r.checks).toEqual([{ name: "length", pass: true }, { name: "height", pass: false }]);
  });

  it("refuses a report without edges and names a malformed member", () => {
    expect(() => parseMeasureReport(JSON.stringify({ pipes: [] }))).toThrow("not a measure report");
    const bad = { ...report, edges: [{ id: [0, 1], start: [1, 2, 3], end: [1, 2], length: 1 }] };
    expect(() => parseMeasureReport(JSON.stringify(bad))).toThrow("edges[0].end is not [x, y, z]");
  });
});
