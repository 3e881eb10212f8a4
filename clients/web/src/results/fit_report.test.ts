import { describe, expect, it } from "vitest";
import { isRefused, parseFitReport, sizeLabel } from "./fit_report";

const report = JSON.stringify({
  units: "m",
  pipes: [
    {
      id: "P7", picks: [[500001.25, 4000002.5, 103.1]], verdict: "pipe", start: [500000.2345, 4000002.5, 103.0],
      end: [500003.2345, 4000002.5, 103.0], direction: [1, 0, 0], radius: 0.05705,
      nominal: { size: "NPS 4", od: 0.1143, standard: "ASME B36.10M", difference: -0.0002, site_catalog: false, alternatives: [] },
      length: 3.0, rms: 0.0014, max_deviation: 0.0042, inliers: 4800, future_member: 1,
      segments: [{ start: [500000.2345, 4000002.5, 103.0], end: [500002.2345, 4000002.5, 103.0], length: 2.0, inliers: 4000 }],
    },
    { id: "W1", picks: [[500010.0, 4000001.0, 101.0]], verdict: "refused: planar", start: null, end: null, direction: null, radius: null, nominal: null, length: null, rms: null, max_deviation: null, inliers: 0, segments: [] },
  ],
});

describe("parseFitReport", () => {
  it("reads cylinders, nominal sizes and refusals", () => {
    const pipes = parseFitReport(report);
    expect(pipes).toHaveLength(2);
    expect(pipes[0].segments[0].end).toEqual([500002.2345, 4000002.5, 103.0]);
    expect(sizeLabel(pipes[0])).toBe("NPS 4 · OD 114.3 mm");
    expect(isRefused(pipes[1])).toBe(true);
    expect(pipes[1].picks[0]).toEqual([500010.0, 4000001.0, 101.0]);
  });

  it("labels an unsnapped fit with its diameter", () => {
    const [p] = parseFitReport(JSON.stringify({ pipes: [{ id: "P1", verdict: "flagged: check", radius: 0.0501, nominal: null, segments: [] }] }));
    expect(sizeLabel(p)).toBe("Ø 100.2 mm (no catalog size)");
  });

  it("names the member that is malformed", () => {
    expect(() => parseFitReport("{}")).toThrow("report.json: no pipes array");
    expect(() => parseFitReport(JSON.stringify({ pipes: [{ id: "P1", verdict: "pipe", radius: "big", segments: [] }] }))).toThrow("pipes[0].radius is not a number");
    expect(() => parseFitReport(JSON.stringify({ pipes: [{ id: "P1", verdict: "pipe", radius: 1, segments: [{ start: [1, 2], end: [1, 2, 3] }] }] }))).toThrow("pipes[0].segments[0].start is not [x, y, z]");
    expect(() => parseFitReport("not json")).toThrow();
  });
});
